"""Morphing: a legal path between two drawings (paper "Morphing").

1. Each end is joined to the vertices of the mesh simplex containing it; Dijkstra
   (networkx, on the graph cached per complex) runs on the vertex-edge graph with edges
   weighted by the L2 distance between the vertex images in IMAGE space (not weight space).
2. Beyond the paper (optional ``shorten``): the path is pulled taut through simplex
   interiors. Points are inserted at segment midpoints and relaxed toward the midpoint of
   their neighbours, and sub-paths are replaced by straight segments, but a move is made
   only if every segment it creates lies inside the complex (an exact segment test) and the
   image-space length does not grow. So the shortened length is <= the Dijkstra length.
3. A spline (scipy make_interp_spline, parameterised by cumulative image-space length) runs
   through the path's points; rows that fall outside the complex are blended toward the
   piecewise-linear path (which is inside) with growing tension until they are inside.

Path points live in weight space; segments are straight in weight space, which for a linear
map is straight in image space, so lengths are exact there (Gram form). For a nonlinear map
lengths are the chords between rendered drawings.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import networkx as nx
import numpy as np
from scipy.interpolate import make_interp_spline
from scipy.spatial import cKDTree

from ..checks import MAX_MORPH_STEPS, check_int, check_weights
from .imagespace import ImageSpace

__all__ = ["MorphResult", "morph", "segments_inside"]

SEGMENT_TOL = 1e-11  # barycentric / affine-hull tolerance of the exact segment test
TENSIONS = (0.25, 0.5, 0.75, 1.0)
MAX_POINTS = 129  # points of the relaxed path (coarse to fine, doubling)
SWEEPS = 16


@dataclass(frozen=True)
class MorphResult:
    """weights (steps, n_d); image-space lengths of the Dijkstra path and of the shortened one;
    path_vertices: the mesh vertices the Dijkstra path visits."""

    weights: np.ndarray
    dijkstra_length: float
    shortened_length: float
    path_vertices: list


class _SegmentTest:
    """Exact 'does segment P-Q lie in the complex' for batches of segments.

    Only simplices near the segment (a KD-tree of simplex centroids) whose bounding box meets
    the segment's are examined; for each, the
    segment's parameter interval inside the simplex comes from its barycentric coordinates
    (linear in t, and the segment must lie in the simplex's affine hull); the segment is
    inside when those intervals cover [0, 1].
    """

    def __init__(self, mesh):
        self.groups = []
        for k in np.unique(mesh.sizes):
            idx = np.flatnonzero(mesh.sizes == k)
            verts = mesh.points[mesh.simplex_array[idx, :k]]  # (s, k, n_d)
            v0 = verts[:, 0, :]
            dpinv = np.linalg.pinv(np.swapaxes(verts[:, 1:, :] - v0[:, None, :], 1, 2)) if k > 1 else None
            centroid = verts.mean(axis=1)
            radius = float(np.linalg.norm(verts - centroid[:, None, :], axis=2).max())
            self.groups.append(
                (int(k), verts, v0, dpinv, verts.min(axis=1), verts.max(axis=1), cKDTree(centroid), radius)
            )

    @staticmethod
    def _coords(X, verts, v0, dpinv, k):
        if k == 1:
            lam = np.ones((len(X), 1))
        else:
            coef = np.einsum("pjn,pn->pj", dpinv, X - v0)
            lam = np.concatenate([1.0 - coef.sum(axis=1, keepdims=True), coef], axis=1)
        resid = np.linalg.norm(np.einsum("pj,pjn->pn", lam, verts) - X, axis=1)
        return lam, resid

    def __call__(self, P: np.ndarray, Q: np.ndarray, chunk: int = 512) -> np.ndarray:
        P, Q = np.atleast_2d(P), np.atleast_2d(Q)
        out = np.empty(len(P), dtype=bool)
        for start in range(0, len(P), chunk):
            out[start : start + chunk] = self._covered(P[start : start + chunk], Q[start : start + chunk])
        return out

    def _covered(self, P, Q):
        tol = SEGMENT_TOL
        lo_seg, hi_seg = np.minimum(P, Q), np.maximum(P, Q)
        mid, half = (P + Q) * 0.5, np.linalg.norm(Q - P, axis=1) * 0.5
        seg_ids, los, his = [], [], []
        for k, verts, v0, dpinv, bmin, bmax, tree, radius in self.groups:
            near = tree.query_ball_point(mid, half + radius + tol, return_sorted=False)
            qi = np.repeat(np.arange(len(P)), [len(n) for n in near])
            sj = np.fromiter(itertools.chain.from_iterable(near), dtype=np.int64, count=len(qi))
            meet = np.all(lo_seg[qi] <= bmax[sj] + tol, axis=1) & np.all(hi_seg[qi] >= bmin[sj] - tol, axis=1)
            qi, sj = qi[meet], sj[meet]
            if len(qi) == 0:
                continue
            args = (verts[sj], v0[sj], None if dpinv is None else dpinv[sj], k)
            lp, rp = self._coords(P[qi], *args)
            lq, rq = self._coords(Q[qi], *args)
            dl = lq - lp
            with np.errstate(divide="ignore", invalid="ignore"):
                bound = (-tol - lp) / dl  # where lp + t dl = -tol
            lo = np.maximum(np.where(dl > 0, bound, -np.inf).max(axis=1), 0.0)
            hi = np.minimum(np.where(dl < 0, bound, np.inf).min(axis=1), 1.0)
            ok = (rp <= tol) & (rq <= tol) & ~((dl == 0) & (lp < -tol)).any(axis=1) & (lo <= hi)
            seg_ids.append(qi[ok])
            los.append(lo[ok])
            his.append(hi[ok])
        out = np.zeros(len(P), dtype=bool)
        if not seg_ids:
            return out
        q, lo, hi = np.concatenate(seg_ids), np.concatenate(los), np.concatenate(his)
        if len(q) == 0:
            return out
        order = np.lexsort((lo, q))
        q, lo, hi = q[order], lo[order], hi[order]
        reach = np.maximum.accumulate(hi + 3.0 * q) - 3.0 * q  # running max of hi, per segment
        first = np.concatenate([[True], q[1:] != q[:-1]])
        prev = np.where(first, 0.0, np.concatenate([[0.0], reach[:-1]]))
        gap = (lo > prev + tol) & (prev < 1.0 - tol)
        last = np.concatenate([first[1:], [True]])  # last interval of each segment
        has = np.unique(q)
        bad = np.unique(q[gap])
        done = q[last & (reach >= 1.0 - tol)]
        out[np.setdiff1d(np.intersect1d(has, done), bad)] = True
        return out


def segments_inside(space: ImageSpace, P, Q) -> np.ndarray:
    """(k,) bool: does each weight-space segment P[i]-Q[i] lie inside the complex (exactly, up to 1e-11)."""
    return space.cached("segment_test", lambda sp: _SegmentTest(sp.mesh))(np.asarray(P, float), np.asarray(Q, float))


def _image_graph(space: ImageSpace) -> nx.Graph:
    mesh = space.mesh
    g = nx.Graph()
    g.add_nodes_from(mesh.graph.nodes)
    e = mesh.edges
    d = space.vertex_distances(e[:, 0], e[:, 1])
    g.add_weighted_edges_from(zip(e[:, 0].tolist(), e[:, 1].tolist(), d.tolist()))
    return g


def _length(space: ImageSpace, P: np.ndarray) -> float:
    return float(space.image_distance(P[:-1], P[1:]).sum()) if len(P) > 1 else 0.0


def _shortcut(space: ImageSpace, P: np.ndarray) -> np.ndarray:
    """Greedy string pulling: from each kept point jump to the farthest of the points
    i+1, i+2, i+4, ... and the last one that it sees along a straight segment inside."""
    keep = [0]
    i = 0
    while i < len(P) - 1:
        js = np.unique(np.minimum(i + 2 ** np.arange(int(np.log2(len(P))) + 2), len(P) - 1))
        ok = segments_inside(space, np.repeat(P[i : i + 1], len(js), axis=0), P[js])
        i = int(js[np.flatnonzero(ok)[-1]]) if ok.any() else i + 1
        keep.append(i)
    return P[keep]


def _relax(space: ImageSpace, P: np.ndarray) -> np.ndarray:
    """Move interior points toward their neighbours' midpoints (odd then even), staying inside."""
    P = P.copy()
    for _ in range(SWEEPS):
        moved = 0
        for parity in (1, 2):
            idx = np.arange(parity, len(P) - 1, 2)
            if len(idx) == 0:
                continue
            A, B, X = P[idx - 1], P[idx + 1], P[idx]
            old = space.image_distance(A, X) + space.image_distance(X, B)
            todo = np.ones(len(idx), dtype=bool)
            for alpha in (1.0, 0.5, 0.25):
                if not todo.any():
                    break
                sel = np.flatnonzero(todo)
                Y = X[sel] + alpha * ((A[sel] + B[sel]) * 0.5 - X[sel])
                new = space.image_distance(A[sel], Y) + space.image_distance(Y, B[sel])
                both = segments_inside(space, np.concatenate([A[sel], Y]), np.concatenate([Y, B[sel]]))
                ok = (new < old[sel] - 1e-12 * (old[sel] + 1e-300)) & both[: len(sel)] & both[len(sel) :]
                P[idx[sel[ok]]] = Y[ok]
                todo[sel[ok]] = False
                moved += int(ok.sum())
        if moved == 0:
            break
    return P


def _shorten(space: ImageSpace, P: np.ndarray) -> np.ndarray:
    start = P
    P = _shortcut(space, P)
    while 2 * len(P) - 1 <= MAX_POINTS:
        fine = np.empty((2 * len(P) - 1, P.shape[1]))
        fine[0::2] = P
        fine[1::2] = (P[:-1] + P[1:]) * 0.5
        before = _length(space, P)
        P = _shortcut(space, _relax(space, fine))
        if before - _length(space, P) <= 1e-9 * max(before, 1e-300):
            break
    # chords of a nonlinear map can grow when points are inserted; never return a longer path
    return P if _length(space, P) <= _length(space, start) else start


def _inside(space: ImageSpace, W: np.ndarray) -> np.ndarray:
    """cx.contains, with rows outside the interpolation simplex answered here (point location
    on the subdivision grid expects weights inside the simplex)."""
    out = np.zeros(len(W), dtype=bool)
    ok = W.min(axis=1) >= -1e-9
    if ok.any():
        out[ok] = space.complex.contains(W[ok])
    return out


def _smooth(space: ImageSpace, P: np.ndarray, steps: int, w_from: np.ndarray, w_to: np.ndarray) -> np.ndarray:
    seg = space.image_distance(P[:-1], P[1:])
    total = float(seg.sum())
    scale = max(total, 1e-300)
    keep = np.concatenate([[True], seg > 1e-12 * scale])
    P, s = P[keep], np.concatenate([[0.0], np.cumsum(seg[keep[1:]])])
    if len(P) < 2 or total <= 0:
        rows = np.repeat(w_from[None], steps, axis=0)
        rows[-1] = w_to
        return rows
    u = s / s[-1]
    tq = np.linspace(0.0, 1.0, steps)
    lin = np.stack([np.interp(tq, u, P[:, j]) for j in range(P.shape[1])], axis=1)
    spline = make_interp_spline(u, P, k=min(3, len(P) - 1))(tq)
    spline /= spline.sum(axis=1, keepdims=True)
    rows = spline.copy()
    inside = _inside(space, rows)
    for tension in TENSIONS:
        if inside.all():
            break
        bad = ~inside
        rows[bad] = (1.0 - tension) * spline[bad] + tension * lin[bad]
        inside[bad] = _inside(space, rows[bad])
    rows[0], rows[-1] = w_from, w_to
    return rows


def morph(space: ImageSpace, w_from, w_to, steps: int = 50, shorten: bool = True) -> MorphResult:
    """A morph of ``steps`` weight rows from w_from to w_to, every row inside the complex."""
    mesh = space.mesh
    a, b = check_weights("w_from", w_from, mesh.n_d), check_weights("w_to", w_to, mesh.n_d)
    steps = check_int("steps", steps, minimum=2, maximum=MAX_MORPH_STEPS)
    loc, _ = mesh.locate(np.stack([a, b]))
    for name, w, j in (("w_from", a, loc[0]), ("w_to", b, loc[1])):
        if j < 0:
            raise ValueError(
                f"{name} = {np.round(w, 6).tolist()} is not inside the complex: morph between legal drawings"
            )
    sa, sb = (mesh.simplices[int(j)] for j in loc)
    # The two ends join the cached graph for this one search and leave it again: copying a
    # graph of a 30,000-simplex complex took most of a morph's time.
    g = space.cached("image_graph", _image_graph)
    try:
        for node, (w, simp) in {"start": (a, sa), "end": (b, sb)}.items():
            d = space.image_distance(np.repeat(w[None], len(simp), axis=0), mesh.points[list(simp)])
            g.add_weighted_edges_from((node, int(v), float(dv)) for v, dv in zip(simp, d))
        if loc[0] == loc[1]:
            g.add_edge("start", "end", weight=float(space.image_distance(a, b)[0]))
        if not nx.has_path(g, "start", "end"):
            raise ValueError(
                f"w_from and w_to are in different components of the complex (simplices {loc[0]} and "
                f"{loc[1]} are not connected): no legal morph joins them"
            )
        nodes = nx.dijkstra_path(g, "start", "end", weight="weight")
    finally:
        g.remove_nodes_from(["start", "end"])
    vertices = [int(v) for v in nodes[1:-1]]
    P = np.vstack([a[None], mesh.points[vertices], b[None]])
    dijkstra_length = _length(space, P)
    if shorten:
        P = _shorten(space, P)
    shortened_length = _length(space, P) if shorten else dijkstra_length
    rows = _smooth(space, P, steps, a, b)
    return MorphResult(
        weights=rows, dijkstra_length=dijkstra_length, shortened_length=shortened_length, path_vertices=vertices
    )
