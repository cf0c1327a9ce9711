"""Projection: the legal drawing closest to a given one (L2 in image space; paper "Projection").

Per simplex we solve ``min |sum_i lam_i V_i - K|^2`` over lam >= 0, sum lam = 1 in Gram form:
only the simplex's Gram matrix ``V_i . V_j`` and the dots ``V_i . K`` are used (paper Eqs.
2-4), so the work per simplex is independent of the number of points N.

Exactness. The paper drops every negative coordinate of the affine least-squares solution at
once and recurses; on an obtuse triangle that can land on the wrong face (see
tests/test_projection.py). We instead enumerate every face of the simplex (2^k - 1 of them,
k <= 9), solve each face's affine least squares (closed form for small faces whose Gram
determinant is safely nonzero, an SVD pseudo-inverse otherwise, so identical or collinear
vertex images do not divide by zero), and keep the feasible solution of least distance; the
true minimiser lies in the relative interior of one face, so this is exact.
All faces of a batch of simplices are solved together (vectorised over simplices).

Branch and bound (linear maps, complexes with a subdivision hierarchy): a priority queue of
subdivision cells keyed by the distance from K to the image of the cell (a lower bound for
every complex simplex inside it), from the root cell down through the cells that hold a
complex simplex; at a leaf cell the complex simplices in it are projected exactly. Up to 8
cells are popped and expanded per round so that numpy works on batches. Search stops when the
best distance found is <= the smallest bound left, so it returns the brute-force answer (up to ties within rounding).

Nonlinear (intrinsic) maps project into the `ImageSpace` approximation: each (refined)
simplex is replaced by the simplex of its rendered vertex images, and the result is the
rendering of the weights found. Bounds are not valid there, so the search is brute force.
Measured on the Roboto Flex "y" family (3 masters, 105 points, complex from its labelling rule
at subdivision level 3; 60 targets = random blends plus noise of 2% of the glyph size;
`benchmarks/bench_ops.py`): the distance of the rendered result exceeds that of a refine=4
reference by, as a fraction of the glyph size, mean 1.1e-5 / max 1.3e-4 at refine=0,
1.8e-6 / 4.6e-5 at refine=1 and 5.1e-7 / 8.6e-6 at refine=2.
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass
from functools import cache

import numpy as np

from .imagespace import ImageSpace

__all__ = ["ProjectionResult", "project", "project_point_to_simplex", "project_simplices"]

FEASIBLE_TOL = 1e-9  # a face solution with a coordinate below -this is outside the face
PINV_RCOND = 1e-12  # relative singular-value cutoff of the face solves
TIE_RTOL = 1e-13  # relative: a larger face must beat a smaller one by more than this


@dataclass(frozen=True)
class ProjectionResult:
    """weights (n_d,), simplex (mesh index), distance (image-space L2 of the result's drawing),
    image (N, 2) the result's points, evaluated: simplex/cell projections done."""

    weights: np.ndarray
    simplex: int
    distance: float
    image: np.ndarray
    evaluated: int = 0


def _psd_solve(M: np.ndarray, r: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """pinv(M) r for stacks of small symmetric PSD matrices M (s, c, n, n), r (s, c, n).

    Sizes up to 3 use the adjugate when the determinant is safely nonzero (relative to the
    trace); the rest (degenerate faces: identical or collinear vertex images) go through an
    SVD pseudo-inverse. Matrices with trace below 1e-14 x scale (s,) count as zero.
    """
    n = M.shape[-1]
    tr = np.einsum("...ii->...", M)
    if n == 1:
        det, adj = M[..., 0, 0], np.ones(M.shape)
    elif n == 2:
        a, b, d = M[..., 0, 0], M[..., 0, 1], M[..., 1, 1]
        det = a * d - b * b
        adj = np.stack([np.stack([d, -b], -1), np.stack([-b, a], -1)], -2)
    elif n == 3:
        adj = np.empty(M.shape)
        for i in range(3):
            for j in range(3):
                r0, r1 = [x for x in range(3) if x != j]
                c0, c1 = [x for x in range(3) if x != i]
                adj[..., i, j] = (-1) ** (i + j) * (M[..., r0, c0] * M[..., r1, c1] - M[..., r0, c1] * M[..., r1, c0])
        det = np.einsum("...j,...j->...", M[..., 0, :], adj[..., :, 0])
    else:
        det, adj = np.zeros(tr.shape), None
    nonzero = tr > 1e-14 * scale[:, None]
    ok = nonzero & (det > PINV_RCOND * (tr / n) ** n)
    x = np.zeros(r.shape)
    if adj is not None and ok.any():
        x[ok] = np.einsum("pij,pj->pi", adj[ok], r[ok]) / det[ok][:, None]
    rest = nonzero & ~ok
    if rest.any():
        x[rest] = np.einsum("pij,pj->pi", np.linalg.pinv(M[rest], rcond=PINV_RCOND, hermitian=True), r[rest])
    return x


@cache
def _faces(k: int) -> tuple[np.ndarray, ...]:
    """For every face size f = 1..k, the (C(k, f), f) array of column subsets, lexicographic."""
    return tuple(np.array(list(itertools.combinations(range(k), f)), dtype=np.int64) for f in range(1, k + 1))


def project_simplices(G: np.ndarray, b: np.ndarray, c) -> tuple[np.ndarray, np.ndarray]:
    """Exact closest points of s simplices to one target, in Gram form.

    G (s, k, k): Gram matrices of each simplex's vertex images; b (s, k): vertex . target;
    c: target . target (scalar or (s,)). Returns (lam (s, k) convex coordinates, squared
    distances (s,)). Ties go to the smaller face, so lam is as sparse as the answer allows.
    """
    G = np.asarray(G, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    s, k = b.shape
    c = np.broadcast_to(np.asarray(c, dtype=np.float64), (s,))
    diag = np.einsum("sii->si", G)
    scale = np.abs(diag).max(axis=1) + np.abs(c) + 1e-300
    tie = TIE_RTOL * scale
    best_d2 = np.full(s, np.inf)
    best_lam = np.zeros((s, k))
    rows = np.arange(s)
    for F in _faces(k):
        n_f, f = F.shape
        if f == 1:
            lamF = np.ones((s, n_f, 1))
            d2 = diag[:, F[:, 0]] - 2.0 * b[:, F[:, 0]] + c[:, None]
        else:
            i0, R = F[:, 0], F[:, 1:]
            G00 = G[:, i0, i0]  # (s, n_f)
            GR0 = G[:, R, i0[:, None]]  # (s, n_f, f-1)
            GRR = G[:, R[:, :, None], R[:, None, :]]  # (s, n_f, f-1, f-1)
            DtD = GRR - GR0[..., :, None] - GR0[..., None, :] + G00[..., None, None]
            rhs = b[:, R] - b[:, i0][..., None] - GR0 + G00[..., None]
            alpha = _psd_solve(DtD, rhs, scale)
            lamF = np.concatenate([1.0 - alpha.sum(axis=-1, keepdims=True), alpha], axis=-1)
            feasible = lamF.min(axis=-1) >= -FEASIBLE_TOL
            lamF = np.clip(lamF, 0.0, None)
            lamF /= np.maximum(lamF.sum(axis=-1, keepdims=True), 1e-300)
            GFF = G[:, F[:, :, None], F[:, None, :]]  # (s, n_f, f, f)
            d2 = (
                np.einsum("sni,snij,snj->sn", lamF, GFF, lamF)
                - 2.0 * np.einsum("sni,sni->sn", lamF, b[:, F])
                + c[:, None]
            )
            d2 = np.where(feasible, d2, np.inf)
        j = np.argmin(d2, axis=1)
        d2j = d2[rows, j]
        better = d2j < best_d2 - tie
        if better.any():
            r = rows[better]
            best_d2[r] = d2j[better]
            best_lam[r] = 0.0
            best_lam[r[:, None], F[j[better]]] = lamF[r, j[better]]
    return best_lam, np.clip(best_d2, 0.0, None)


def project_point_to_simplex(G, b, c) -> tuple[np.ndarray, float]:
    """Exact closest point of one simplex to a target in Gram form.

    G (k, k): Gram matrix ``V_i . V_j`` of the vertex images; b (k,): ``V_i . K``; c: ``K . K``.
    Returns (lam (k,) convex coordinates of the closest point, its distance |lam V - K|).
    """
    G = np.asarray(G, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if G.ndim != 2 or G.shape[0] != G.shape[1] or b.shape != (G.shape[0],):
        raise ValueError(f"expected G (k, k) and b (k,), got {G.shape} and {b.shape}")
    lam, d2 = project_simplices(G[None], b[None], float(c))
    return lam[0], float(np.sqrt(d2[0]))


def _project_mesh(space: ImageSpace, idx: np.ndarray, dots: np.ndarray, kk: float):
    """Project into mesh simplices ``idx`` (grouped by size): (lam (len, n_max), d2 (len,))."""
    mesh = space.mesh
    sa = mesh.simplex_array
    sizes = mesh.sizes[idx]
    lam = np.zeros((len(idx), sa.shape[1]))
    d2 = np.empty(len(idx))
    for k in np.unique(sizes):
        sel = np.flatnonzero(sizes == k)
        j = idx[sel]
        lam_k, d2[sel] = project_simplices(space.simplex_grams[j, :k, :k], dots[sa[j, :k]], kk)
        lam[sel, :k] = lam_k
    return lam, d2


class _Tree:
    """The subdivision cells above a complex's simplices, per level (for branch and bound)."""

    def __init__(self, space: ImageSpace):
        h = space.mesh.hierarchy
        if h is None:
            raise ValueError("branch and bound needs the complex's subdivision hierarchy; use method='brute'")
        self.depth = h.level
        active: list = [None] * (h.level + 1)
        active[h.level] = np.unique(h.leaf_of_simplex)
        for lev in range(h.level, 0, -1):
            active[lev - 1] = np.unique(h.level_data(lev).parent[active[lev]])
        self.active = active
        self.cells = [h.level_data(lev).cell_weights()[a] for lev, a in enumerate(active)]  # (a, n_d, n_d)
        self.grams = [np.einsum("cia,ab,cjb->cij", P, space.gram, P, optimize=True) for P in self.cells]
        self.children = []  # per level < depth: (indptr, positions in the next level's active list)
        for lev in range(h.level):
            par = h.level_data(lev + 1).parent[active[lev + 1]]
            pos = np.searchsorted(active[lev], par)
            order = np.argsort(pos, kind="stable")
            indptr = np.searchsorted(pos[order], np.arange(len(active[lev]) + 1))
            self.children.append((indptr, order))
        leaf_pos = np.searchsorted(active[h.level], h.leaf_of_simplex)
        order = np.argsort(leaf_pos, kind="stable")
        self.leaf_simplices = (np.searchsorted(leaf_pos[order], np.arange(len(active[h.level]) + 1)), order)

    def bounds(self, lev: int, pos: np.ndarray, kx: np.ndarray, kk: float) -> np.ndarray:
        P = self.cells[lev][pos]
        return project_simplices(self.grams[lev][pos], P @ kx, kk)[1]


def _gather(csr, pos: np.ndarray) -> np.ndarray:
    indptr, items = csr
    return np.concatenate([items[indptr[p] : indptr[p + 1]] for p in pos]) if len(pos) else items[:0]


def _bnb(space: ImageSpace, dots: np.ndarray, kx: np.ndarray, kk: float, batch: int = 8):
    tree = space.cached("bnb_tree", _Tree)
    slack = 1e-12 * (float(np.abs(np.diag(space.gram)).max()) + abs(kk))
    best = (np.inf, -1, None)
    evaluated = 1
    heap = [(float(tree.bounds(0, np.arange(1), kx, kk)[0]), 0, 0)]
    while heap and heap[0][0] <= best[0] + slack:
        popped: list[tuple[float, int, int]] = []
        while heap and len(popped) < batch and heap[0][0] <= best[0] + slack:
            popped.append(heapq.heappop(heap))
        for lev in sorted({p[1] for p in popped}):
            pos = np.array([p[2] for p in popped if p[1] == lev], dtype=np.int64)
            if lev < tree.depth:
                kids = _gather(tree.children[lev], pos)
                bd = tree.bounds(lev + 1, kids, kx, kk)
                evaluated += len(kids)
                for bnd, kid in zip(bd.tolist(), kids.tolist()):
                    if bnd <= best[0] + slack:
                        heapq.heappush(heap, (bnd, lev + 1, kid))
            else:
                simp = _gather(tree.leaf_simplices, pos)
                lam, d2 = _project_mesh(space, simp, dots, kk)
                evaluated += len(simp)
                j = int(np.argmin(d2))
                if d2[j] < best[0]:
                    best = (float(d2[j]), int(simp[j]), lam[j])
    return best[1], best[2], evaluated


def project(space: ImageSpace, points_or_image_vector, method: str = "bnb") -> ProjectionResult:
    """The closest point of the complex to a drawing, in image space (L2).

    ``points_or_image_vector``: a Drawing, (N, 2) points or a (2N,) image vector.
    ``method``: "bnb" (branch and bound over the subdivision hierarchy; falls back to brute
    force when the complex has no hierarchy or the map is nonlinear) or "brute" (every simplex).
    """
    if method not in ("bnb", "brute"):
        raise ValueError(f"method must be 'bnb' or 'brute', got {method!r}")
    K = space.target_vector(points_or_image_vector)
    dots, kk = space.vertex_dots(K)
    mesh = space.mesh
    if method == "bnb" and space.linear and mesh.hierarchy is not None:
        j, lam, evaluated = _bnb(space, dots, space.centred @ (K - space.center), kk)
    else:
        lam_all, d2 = _project_mesh(space, np.arange(len(mesh)), dots, kk)
        j = int(np.argmin(d2))
        lam, evaluated = lam_all[j], len(mesh)
    k = int(mesh.sizes[j])
    w = lam[:k] @ mesh.points[mesh.simplex_array[j, :k]]
    image = space.render_weights(w)[0]
    distance = float(np.linalg.norm(image.reshape(-1) - K))
    return ProjectionResult(weights=w, simplex=j, distance=distance, image=image, evaluated=evaluated)
