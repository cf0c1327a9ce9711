"""Final construction (paper): legal sample points -> simplicial complex.

Every edge touching an illegal point is removed; the maximal cliques of what remains
all lie inside leaf simplices, so each leaf contributes its legal face, and a face is
kept only when no other leaf's legal face strictly contains it (largest first, as in
the paper). The result may have mixed dimension, holes and several components.
"""

from __future__ import annotations

import numpy as np

from ..complex import Hierarchy, SimplicialComplex
from ..geometry.subdivision import subdivision_level

PAIR_CHUNK = 400_000  # (face, candidate leaf) pairs per batch of the containment test: bounds its memory


def reconstruct(legal: np.ndarray, d: int, level: int) -> SimplicialComplex:
    """Build the complex from a boolean label per point of `subdivision_level(d, level)`."""
    lv = subdivision_level(d, level)
    legal = np.asarray(legal, dtype=bool)
    if legal.shape != (len(lv.numerators),):
        raise ValueError(f"need one label per level-{level} point ({len(lv.numerators)}), got {legal.shape}")
    leaves = lv.simplices
    mask = legal[leaves]  # (L, n)
    size = mask.sum(axis=1)
    n_leaves, n = leaves.shape
    # each leaf's legal face as a sorted row padded with -1 (vertex ids are sorted within a row)
    faces = np.where(mask, leaves, -1)
    faces = -np.sort(-faces, axis=1)  # legal ids first (descending), -1 last
    keep_leaf = size > 0
    uface, face_of_leaf = np.unique(faces, axis=0, return_inverse=True)
    face_of_leaf = face_of_leaf.reshape(-1)
    usize = (uface >= 0).sum(axis=1)
    # the leaf with the largest legal face containing each unique face; a face is maximal
    # when that largest face is itself (the largest such face is always maximal)
    best_leaf = _largest_containing_leaf(uface, usize, leaves, size, len(lv.numerators))
    # faces of full legal leaves are maximal, so best_leaf is defined for every legal face
    best_face = np.where(best_leaf >= 0, face_of_leaf[np.maximum(best_leaf, 0)], -1)
    is_max = (best_face == np.arange(len(uface))) & (usize > 0)
    max_ids = np.flatnonzero(is_max)
    uniq = uface[max_ids]
    rep_of_face = np.full(len(uface), -1, dtype=np.int64)
    rep_of_face[max_ids] = np.arange(len(max_ids))
    first_leaf = np.full(len(uface), -1, dtype=np.int64)
    first_leaf[face_of_leaf[::-1]] = np.arange(n_leaves)[::-1]
    rep_leaves = first_leaf[max_ids]

    used = np.unique(uniq[uniq >= 0])
    vertex_id = np.full(len(lv.numerators), -1, dtype=np.int64)
    vertex_id[used] = np.arange(len(used))
    simplices = [tuple(sorted(int(vertex_id[v]) for v in row if v >= 0)) for row in uniq]

    leaf_simplex = np.where(keep_leaf, rep_of_face[np.maximum(best_face[face_of_leaf], 0)], -1)
    hierarchy = Hierarchy(dim=d, level=level, leaf_of_simplex=rep_leaves, grid_vertex=used, leaf_simplex=leaf_simplex)
    return SimplicialComplex(lv.weights[used], simplices, hierarchy=hierarchy)


def _largest_containing_leaf(uface, usize, leaves, size, n_points):
    """For each face (rows of point ids padded with -1), the leaf with the most legal
    vertices among the leaves that contain the whole face (-1 for the empty face)."""
    n = leaves.shape[1]
    order = np.argsort(leaves, axis=None, kind="stable")
    leaf_of_entry = order // n
    starts = np.searchsorted(leaves.reshape(-1)[order], np.arange(n_points + 1))
    out = np.full(len(uface), -1, dtype=np.int64)
    best_size = np.full(len(uface), -1, dtype=np.int64)
    # a face with every vertex of its leaf legal cannot be contained in a larger one
    full = np.flatnonzero(usize == n)
    if len(full):
        full_leaf = np.flatnonzero(size == n)
        key = np.sort(leaves[full_leaf], axis=1)
        ukey = np.sort(uface[full], axis=1)
        _, pos_leaf = np.unique(key, axis=0, return_index=True)  # lexicographic order of the sorted rows
        order_u = np.lexsort(ukey.T[::-1])
        out[full[order_u]] = full_leaf[pos_leaf]
        best_size[full] = n
    faces = np.flatnonzero((usize > 0) & (usize < n))
    # walk the candidates of each face from its least shared vertex
    fv_all = uface[faces]
    deg_all = np.where(fv_all >= 0, starts[np.maximum(fv_all, 0) + 1] - starts[np.maximum(fv_all, 0)], np.inf)
    pick = np.argmin(deg_all, axis=1)
    first = fv_all[np.arange(len(faces)), pick]
    deg = starts[first + 1] - starts[first]
    bounds = np.concatenate([[0], np.cumsum(deg)])
    # process the (face, candidate leaf) pairs in chunks to bound memory
    # a batch starts at the face whose pairs cross a multiple of PAIR_CHUNK; the last ends after the last face
    cut = np.r_[np.searchsorted(bounds, np.arange(0, bounds[-1], PAIR_CHUNK)), len(faces)]
    for lo, hi in zip(cut[:-1], cut[1:]):
        if hi <= lo:
            continue
        f = faces[lo:hi]
        d = deg[lo:hi]
        pair_face = np.repeat(f, d)
        offs = np.arange(d.sum()) - np.repeat(np.cumsum(d) - d, d)
        pair_leaf = leaf_of_entry[np.repeat(starts[first[lo:hi]], d) + offs]
        fv = uface[pair_face]  # (p, n)
        lv_ = leaves[pair_leaf]  # (p, n)
        has = (fv[:, :, None] == lv_[:, None, :]).any(axis=2) | (fv < 0)
        ok = has.all(axis=1)
        pf, pl = pair_face[ok], pair_leaf[ok]
        ps = size[pl]
        srt = np.lexsort((ps, pf))
        pf, pl, ps = pf[srt], pl[srt], ps[srt]
        last = np.r_[pf[1:] != pf[:-1], True]
        pf, pl, ps = pf[last], pl[last], ps[last]
        better = ps > best_size[pf]
        out[pf[better]] = pl[better]
        best_size[pf[better]] = ps[better]
    return out
