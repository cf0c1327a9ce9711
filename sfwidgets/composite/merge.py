"""Merging subset complexes into one complex over all drawings (the union's complex).

Each subset's complex lives in the weights of its own drawings. `merge_complexes` embeds the
vertices into the weights over all n drawings (zeros outside the subset) and identifies equal
vertices by exact integer keys (subdivision weights are dyadic: multiples of 2**-KEY_BITS),
keeps duplicate simplices once and drops simplices that are faces of another one, so every
simplex of the result is maximal. `UnionComplex` locates points through the subsets' own
grids instead of searching the merged simplices.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sparse

from ..complex import DEFAULT_TOL, SimplicialComplex
from ..geometry.subdivision import KEY_BITS

__all__ = ["MergedComplex", "UnionComplex", "merge_complexes", "exact_keys", "KEY_SCALE"]

#: subdivision weights are multiples of 1 / KEY_SCALE: weights x KEY_SCALE are exact integer keys
KEY_SCALE = float(1 << KEY_BITS)


@dataclass(frozen=True)
class MergedComplex:
    """The union complex and where its parts came from.

    complex: over all n drawings; simplex_subset (S,): the subset each simplex came from (the
    first one when several had it); vertex_subsets (m, n_subsets) bool: which subsets have each
    vertex; keys (m, n) int64: exact weight numerators over 2**KEY_BITS; dropped: duplicate or
    subsumed simplices removed.
    """

    complex: SimplicialComplex
    simplex_subset: np.ndarray
    vertex_subsets: np.ndarray
    keys: np.ndarray
    dropped: int


def exact_keys(points: np.ndarray, which: str) -> np.ndarray:
    """(m, n) int64 keys of weight rows (weights x KEY_SCALE), or a ValueError naming `which`
    when a row is not on the subdivision grid (merging is exact only there)."""
    keys = np.rint(points * KEY_SCALE).astype(np.int64)
    if not np.array_equal(keys / KEY_SCALE, points):
        bad = int(np.flatnonzero(np.any(keys / KEY_SCALE != points, axis=1))[0])
        raise ValueError(
            f"{which}: vertex {bad} has weights {points[bad].tolist()} that are not multiples of "
            f"2**-{KEY_BITS}; only complexes built on the subdivision grid can be merged exactly"
        )
    return keys


class UnionComplex(SimplicialComplex):
    """The merged complex. Point location goes through the subsets' complexes (each on its
    subdivision grid: no search over simplices) and maps the simplex found to the merged one.

    parts: the subset complexes; subsets: their drawings; vertex_maps[i] (m_i,): merged vertex
    of every vertex of part i; part_simplex[i] (S_i,): the merged simplex holding each simplex
    of part i (itself, or the simplex it is a face of).
    """

    def __init__(self, points, simplices, parts, subsets, vertex_maps, part_simplex):
        super().__init__(points, simplices)
        self.parts = list(parts)
        self.subsets = [tuple(int(v) for v in s) for s in subsets]
        self.vertex_maps = list(vertex_maps)
        self.part_simplex = list(part_simplex)

    def locate(self, weights, tol: float = DEFAULT_TOL) -> tuple[np.ndarray, np.ndarray]:
        """As `SimplicialComplex.locate` (simplex index or -1, local coordinates aligned with
        `simplex_array`), located in the first subset whose complex holds the point."""
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        if w.ndim != 2 or w.shape[1] != self.n_d:
            raise ValueError(f"weights must have {self.n_d} columns (one per drawing), got shape {w.shape}")
        n_max = self.simplex_array.shape[1]
        found = np.full(len(w), -1, dtype=np.int64)
        local = np.full((len(w), n_max), np.nan)
        valid = (
            np.all(np.isfinite(w), axis=1)
            & (w.min(axis=1) >= -tol)
            & (np.abs(w.sum(axis=1) - 1.0) <= max(tol, 1e-12) * self.n_d)
        )
        if not len(self):
            return found, local
        for s, sub in enumerate(self.subsets):
            part = self.parts[s]
            if not len(part):
                continue
            outside = np.setdiff1d(np.arange(self.n_d), sub)
            rows = np.flatnonzero(valid & (found < 0) & ~np.any(w[:, outside] > tol, axis=1))
            if not len(rows):
                continue
            loc = np.clip(w[rows][:, list(sub)], 0.0, None)
            loc /= loc.sum(axis=1, keepdims=True)
            js, lam = part.locate(loc, tol)
            hit = js >= 0
            if not hit.any():
                continue
            r, j = rows[hit], js[hit]
            merged = self.part_simplex[s][j]
            pv = part.simplex_array[j]
            mv = np.where(pv >= 0, self.vertex_maps[s][np.maximum(pv, 0)], -2)
            match = self.simplex_array[merged][:, :, None] == mv[:, None, :]  # (h, n_max, n_max_part)
            coords = (match * np.nan_to_num(lam[hit])[:, None, :]).sum(axis=2)
            found[r] = merged
            local[r] = coords / coords.sum(axis=1, keepdims=True)
        return found, local


def merge_complexes(
    complexes: Sequence[SimplicialComplex], subsets: Sequence[Sequence[int]], n_d: int
) -> MergedComplex:
    """Merge subset complexes into one complex over n_d drawings.

    complexes[i] lives in the weights of drawings ``subsets[i]`` (column j is drawing
    subsets[i][j]). Vertices are identified by exact keys, duplicate simplices kept once and
    simplices contained in another simplex dropped, so every simplex of the result is maximal.
    """
    if len(complexes) != len(subsets):
        raise ValueError(f"{len(complexes)} complexes for {len(subsets)} subsets")
    key_rows, simp_rows, simp_sizes, simp_subset, vert_subset = [], [], [], [], []
    offset = 0
    for i, (cx, sub) in enumerate(zip(complexes, subsets)):
        sub = [int(s) for s in sub]
        if cx.n_d != len(sub):
            raise ValueError(f"complex {i} has {cx.n_d} weights per vertex but subset {i} names {len(sub)} drawings")
        if min(sub) < 0 or max(sub) >= n_d:
            raise ValueError(f"subset {i} = {tuple(sub)} names a drawing outside 0..{n_d - 1}")
        emb = np.zeros((cx.n_vertices, n_d))
        emb[:, sub] = cx.points
        key_rows.append(exact_keys(emb, f"complex {i} (subset {tuple(sub)})"))
        vert_subset.append(np.full(cx.n_vertices, i, dtype=np.int64))
        n_max_i = cx.simplex_array.shape[1] if len(cx) else 1
        sa_i = cx.simplex_array if len(cx) else np.zeros((0, n_max_i), dtype=np.int64)
        simp_rows.append(np.where(sa_i >= 0, sa_i + offset, -1))
        simp_sizes.append(cx.sizes if len(cx) else np.zeros(0, dtype=np.int64))
        simp_subset.append(np.full(len(cx), i, dtype=np.int64))
        offset += cx.n_vertices
    keys_all = np.concatenate(key_rows) if key_rows else np.zeros((0, n_d), dtype=np.int64)
    keys, inverse = np.unique(keys_all, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    m = len(keys)
    owner = np.concatenate(vert_subset) if vert_subset else np.zeros(0, dtype=np.int64)
    vertex_subsets = np.zeros((m, len(subsets)), dtype=bool)
    vertex_subsets[inverse, owner] = True
    points = keys / KEY_SCALE
    counts = [cx.n_vertices for cx in complexes]
    starts = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    vertex_maps = [inverse[starts[i] : starts[i + 1]] for i in range(len(complexes))]

    n_max = max(r.shape[1] for r in simp_rows) if simp_rows else 1
    total = sum(len(r) for r in simp_rows)
    sa = np.full((total, n_max), -1, dtype=np.int64)
    row = 0
    for r in simp_rows:
        sa[row : row + len(r), : r.shape[1]] = np.where(r >= 0, inverse[np.maximum(r, 0)], -1)
        row += len(r)
    sizes = np.concatenate(simp_sizes) if simp_sizes else np.zeros(0, dtype=np.int64)
    origin = np.concatenate(simp_subset) if simp_subset else np.zeros(0, dtype=np.int64)
    big = np.iinfo(np.int64).max  # sort each simplex's vertex ids, padding last
    sa = np.where(sa >= 0, sa, big)
    sa.sort(axis=1)
    sa[sa == big] = -1

    container = _containers(sa, sizes, vertex_subsets.sum(axis=1) >= 2, m)
    keep = container < 0
    new_index = np.cumsum(keep) - 1
    rep = np.where(keep, new_index, new_index[np.maximum(container, 0)])
    simp_starts = np.concatenate([[0], np.cumsum([len(r) for r in simp_rows])]).astype(np.int64)
    part_simplex = [rep[simp_starts[i] : simp_starts[i + 1]] for i in range(len(complexes))]
    kept = np.flatnonzero(keep)
    simplices = [tuple(r[:k]) for r, k in zip(sa[kept].tolist(), sizes[kept].tolist())]
    cx = UnionComplex(points, simplices, complexes, subsets, vertex_maps, part_simplex)
    return MergedComplex(cx, origin[kept], vertex_subsets, keys, int((~keep).sum()))


def _containers(sa: np.ndarray, sizes: np.ndarray, shared_vertex: np.ndarray, m: int) -> np.ndarray:
    """(S,) for every simplex that is a proper face of another one, or a later duplicate, the
    simplex kept in its place (the largest containing one, the first among equals); -1 if kept.

    Within one subset every simplex is maximal, so only simplices made of vertices that
    several subsets have can be redundant; their containment counts come from one sparse
    product of the simplex-vertex incidence matrix.
    """
    S = len(sa)
    container = np.full(S, -1, dtype=np.int64)
    if S == 0:
        return container
    valid = sa >= 0
    rows = np.repeat(np.arange(S), valid.sum(axis=1))
    inc = sparse.csr_matrix((np.ones(len(rows)), (rows, sa[valid])), shape=(S, m))
    cand = np.flatnonzero(np.all(np.where(valid, shared_vertex[np.maximum(sa, 0)], True), axis=1))
    if len(cand) == 0:
        return container
    common = (inc[cand] @ inc.T).tocoo()
    c, t, n = cand[common.row], common.col, np.rint(common.data).astype(np.int64)
    inside = (n == sizes[c]) & (t != c) & ((sizes[t] > sizes[c]) | ((sizes[t] == sizes[c]) & (t < c)))
    c, t = c[inside], t[inside]
    order = np.lexsort((t, -sizes[t], c))  # per c: largest container first, then lowest index
    c, t = c[order], t[order]
    first = np.concatenate([[True], c[1:] != c[:-1]]) if len(c) else np.zeros(0, dtype=bool)
    container[c[first]] = t[first]
    return container
