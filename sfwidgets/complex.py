"""SimplicialComplex: the legal region as simplices over barycentric weights.

The complex lives in the interpolation simplex of n_d drawings: its vertices are weight
vectors (rows of ``points``, each summing to 1) and its simplices are tuples of vertex
indices of mixed dimension (only maximal ones are stored). Everything the operations
and widgets need is here as arrays: padded simplex index arrays, volumes, edges, the
vertex-edge graph and the simplex adjacency (networkx), point location and the
subdivision hierarchy the complex was built on (for branch and bound).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property

import networkx as nx
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .checks import check_weights
from .geometry.simplex import simplex_volumes
from .geometry.subdivision import leaf_index, subdivision_level

DEFAULT_TOL = 1e-9


@dataclass(frozen=True)
class Hierarchy:
    """Where a complex came from in the Freudenthal subdivision (see geometry.subdivision).

    dim: d = n_d - 1; level: the leaf level; leaf_of_simplex: (S,) the leaf each maximal
    simplex is a face of; grid_vertex: (m,) the level's point index of every complex vertex;
    leaf_simplex: (leaves,) for every leaf of the level, a maximal simplex that contains the
    leaf's legal face (-1 when the leaf has no legal vertex).
    cells: True when the simplices are not faces of the level's leaves but lie inside them
    (a refined and cut mesh, `authoring.cutting`): point location then tests the simplices of
    the point's leaf (grid_vertex and leaf_simplex are unused).
    refined_depth: refined meshes, (S,) the bisections below its base leaf of the leaf each
    simplex lies in (deepest along the boundary, graded away from it); what the 3-D view colours
    to show where the boundary is being refined. None otherwise.
    """

    dim: int
    level: int
    leaf_of_simplex: np.ndarray
    grid_vertex: np.ndarray
    leaf_simplex: np.ndarray
    cells: bool = False
    refined_depth: np.ndarray | None = None

    def level_data(self, level: int | None = None):
        """The subdivision level (points, leaves) this complex was built on, or another ``level`` of it."""

        return subdivision_level(self.dim, self.level if level is None else level)


#: the four faces of a tetrahedron (positions in its vertex row) and the vertex opposite each
TET_FACES = np.array([(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)])
TET_OPPOSITE = np.array([3, 2, 1, 0])


def boundary_face_mask(tets) -> np.ndarray:
    """(4T,) bool over the faces ``tets[:, TET_FACES]`` flattened (in that order): True for a face
    that belongs to exactly one of the tetrahedra (the outer surface, walls of holes included).

    Each face is keyed by one integer (its sorted vertex ids in mixed radix), so counting shared
    faces is a 1-D unique instead of a row-wise one (about 20 times faster on 700,000 faces)."""
    tets = np.asarray(tets, dtype=np.int64).reshape(-1, 4)
    if not len(tets):
        return np.zeros(0, dtype=bool)
    faces = np.sort(tets[:, TET_FACES].reshape(-1, 3), axis=1)
    m = int(faces.max()) + 1
    if m < 1 << 21:  # three ids fit one int64
        _, inverse, counts = np.unique(
            (faces[:, 0] * m + faces[:, 1]) * m + faces[:, 2], return_inverse=True, return_counts=True
        )
    else:
        _, inverse, counts = np.unique(faces, axis=0, return_inverse=True, return_counts=True)
    return counts[inverse.ravel()] == 1


class SimplicialComplex:
    """A simplicial complex of legal simplices in the (n_d - 1)-simplex of weights.

    Parameters
    ----------
    points : (m, n_d) barycentric weights of the vertices.
    simplices : iterable of tuples of vertex indices (maximal simplices, any dimension).
    hierarchy : optional `Hierarchy` for fast point location and branch and bound.
    """

    def __init__(self, points, simplices, hierarchy: Hierarchy | None = None):
        pts = np.array(points, dtype=np.float64)
        if pts.ndim != 2:
            raise ValueError(f"points must be (m, n_d), got shape {pts.shape}")
        if len(pts):
            check_weights("points of the complex", pts, pts.shape[1], rows=True)
        if isinstance(simplices, np.ndarray) and simplices.ndim == 2 and simplices.dtype.kind in "iu":
            # one dimension, as an array (refined complexes: 10^5 simplices): checked vectorised
            arr = np.asarray(simplices, dtype=np.int64)
            srt = np.sort(arr, axis=1)
            if arr.shape[1] == 0:
                raise ValueError("simplex 0 is empty")
            bad = np.flatnonzero((srt[:, 1:] == srt[:, :-1]).any(axis=1) | (srt[:, 0] < 0) | (srt[:, -1] >= len(pts)))
            if len(bad):
                raise ValueError(
                    f"simplex {bad[0]} repeats a vertex or refers to one outside 0..{len(pts) - 1}: "
                    f"{tuple(arr[bad[0]].tolist())}"
                )
            pts.setflags(write=False)
            self.points = pts
            self.hierarchy = hierarchy  # `simplices` (tuples) is made from the array when first read
            self.__dict__["simplex_array"] = arr
            self.__dict__["sizes"] = np.full(len(arr), arr.shape[1], dtype=np.int64)
            return
        simp = [tuple(int(i) for i in s) for s in simplices]
        for j, s in enumerate(simp):
            if not s:
                raise ValueError(f"simplex {j} is empty")
            if len(set(s)) != len(s):
                raise ValueError(f"simplex {j} repeats a vertex: {s}")
            if min(s) < 0 or max(s) >= len(pts):
                raise ValueError(f"simplex {j} refers to a vertex outside 0..{len(pts) - 1}: {s}")
        pts.setflags(write=False)
        self.points = pts
        self.simplices = simp
        self.hierarchy = hierarchy

    # ------------------------------------------------------------------ basic facts
    @property
    def n_d(self) -> int:
        """Number of weights per point: the drawings the complex is over."""
        return self.points.shape[1]

    @property
    def n_vertices(self) -> int:
        """Number of vertices (rows of ``points``)."""
        return len(self.points)

    def __len__(self) -> int:
        arr = self.__dict__.get("simplex_array")
        return len(arr) if arr is not None and "simplices" not in self.__dict__ else len(self.simplices)

    def __repr__(self) -> str:
        dims = ", ".join(f"{n} of dim {k}" for k, n in sorted(self.counts_by_dim().items(), reverse=True))
        return f"SimplicialComplex({self.n_vertices} vertices; {len(self)} simplices: {dims or 'none'})"

    @cached_property
    def simplices(self) -> list[tuple[int, ...]]:
        """The maximal simplices as tuples of vertex indices (built from `simplex_array` when the
        complex was given an array)."""
        return list(map(tuple, self.__dict__["simplex_array"].tolist()))

    @cached_property
    def sizes(self) -> np.ndarray:
        """(S,) number of vertices of each simplex."""
        return np.array([len(s) for s in self.simplices], dtype=np.int64)

    @property
    def dims(self) -> np.ndarray:
        """(S,) dimension of every maximal simplex (its vertex count minus one)."""
        return self.sizes - 1

    def counts_by_dim(self) -> dict[int, int]:
        """Number of maximal simplices of each dimension: {dimension: count}."""
        vals, counts = np.unique(self.dims, return_counts=True)
        return {int(v): int(c) for v, c in zip(vals, counts)}

    @cached_property
    def simplex_array(self) -> np.ndarray:
        """(S, n_max) vertex indices, padded with -1."""
        n_max = int(self.sizes.max()) if len(self) else 1
        arr = np.full((len(self), n_max), -1, dtype=np.int64)
        for j, s in enumerate(self.simplices):
            arr[j, : len(s)] = s
        return arr

    def simplex_points(self, j: int) -> np.ndarray:
        """(k, n_d) weights of simplex j's vertices."""
        return self.points[list(self.simplices[j])]

    @cached_property
    def volumes(self) -> np.ndarray:
        """(S,) k-volume of each simplex in weight space (Gram determinant; points count 1)."""
        vol = np.empty(len(self))
        for k in np.unique(self.sizes):
            idx = np.flatnonzero(self.sizes == k)
            verts = self.points[self.simplex_array[idx, :k]]
            vol[idx] = simplex_volumes(verts)
        return vol

    @cached_property
    def edges(self) -> np.ndarray:
        """(E, 2) sorted unique edges of all simplices."""
        out = []
        for k in np.unique(self.sizes):
            if k < 2:
                continue
            arr = self.simplex_array[self.sizes == k, :k]
            pairs = np.array(list(itertools.combinations(range(k), 2)))
            out.append(np.sort(arr[:, pairs].reshape(-1, 2), axis=1))
        if not out:
            return np.zeros((0, 2), dtype=np.int64)
        e = np.concatenate(out)
        m = int(e.max()) + 1  # one int64 code per edge (a row-wise unique sorts slow void scalars)
        return np.stack(np.divmod(np.unique(e[:, 0] * m + e[:, 1]), m), axis=1)

    @cached_property
    def vertex_simplices(self) -> list[np.ndarray]:
        """For every vertex, the indices of the simplices that contain it."""
        members: list[list[int]] = [[] for _ in range(self.n_vertices)]
        for j, s in enumerate(self.simplices):
            for v in s:
                members[v].append(j)
        return [np.array(m, dtype=np.int64) for m in members]

    @cached_property
    def graph(self) -> nx.Graph:
        """The vertex-edge graph (nodes are vertex indices; attribute 'weights' on nodes)."""
        g = nx.Graph()
        used: np.ndarray | list = np.unique(self.simplex_array[self.simplex_array >= 0]) if len(self) else []
        g.add_nodes_from(int(v) for v in used)
        g.add_edges_from((int(a), int(b)) for a, b in self.edges)
        return g

    @cached_property
    def adjacency(self) -> nx.Graph:
        """Simplices as nodes, an edge where two simplices share a face ('face': shared vertices)."""
        g = nx.Graph()
        g.add_nodes_from(range(len(self)))
        sets = [frozenset(s) for s in self.simplices]
        for members in self.vertex_simplices:
            for a, b in itertools.combinations(members.tolist(), 2):
                if not g.has_edge(a, b):
                    g.add_edge(a, b, face=tuple(sorted(sets[a] & sets[b])))
        return g

    def n_components(self) -> int:
        """Connected components of the complex (simplices joined through shared faces)."""
        return int(self.component_of.max()) + 1 if len(self) else 0

    @cached_property
    def component_of(self) -> np.ndarray:
        """(S,) int: the connected component ("part") of every simplex, numbered by size: part 0
        has the most simplices; a stray vertex (an isolated legal point) is a part of its own.
        Two points are joined by a legal morph exactly when they are in one part."""
        S = len(self)
        if not S:
            return np.zeros(0, dtype=np.int64)

        # simplices and vertices as one bipartite graph: a simplex is joined to its vertices
        sa = self.simplex_array
        rows, cols = np.nonzero(sa >= 0)
        n_v = int(sa.max()) + 1
        g = coo_matrix((np.ones(len(rows)), (rows, S + sa[rows, cols])), shape=(S + n_v, S + n_v))
        _, raw = connected_components(g, directed=False)
        raw = raw[:S]
        counts = np.bincount(raw)
        first = np.full(len(counts), S)
        np.minimum.at(first, raw, np.arange(S))
        order = np.lexsort((first, -counts))  # most simplices first, ties by first simplex
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        return rank[raw].astype(np.int64)

    def parts_of(self, weights, tol: float = DEFAULT_TOL) -> np.ndarray:
        """(k,) int: the part (``component_of``) holding each weight vector, -1 outside the complex."""
        found, _ = self.locate(weights, tol)
        return np.where(found >= 0, self.component_of[np.maximum(found, 0)], -1)

    def part_sizes(self) -> np.ndarray:
        """(P,) the number of simplices of every part, and (P,) their top dimension, as a
        (P, 2) int array: column 0 simplices, column 1 dimension."""
        labels = self.component_of
        n = int(labels.max()) + 1 if len(labels) else 0
        counts = np.bincount(labels, minlength=n)
        dims = np.zeros(n, dtype=np.int64)
        np.maximum.at(dims, labels, self.sizes - 1)
        return np.column_stack([counts, dims])

    # ------------------------------------------------------------------ point location
    def locate(self, weights, tol: float = DEFAULT_TOL) -> tuple[np.ndarray, np.ndarray]:
        """The simplex containing each weight vector, and the point's coordinates in it.

        Returns (simplex (k,) int, -1 where outside; local (k, n_max) barycentric coordinates
        aligned with `simplex_array` columns, NaN where outside). Inclusive of boundaries up
        to ``tol``.
        """
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        if w.shape[1] != self.n_d:
            raise ValueError(f"weights must have {self.n_d} columns (one per drawing), got {w.shape[1]}")
        in_simplex = (
            np.all(np.isfinite(w), axis=1)
            & (w.min(axis=1) >= -tol)
            & (np.abs(w.sum(axis=1) - 1.0) <= max(tol, 1e-12) * self.n_d)
        )
        found = np.full(len(w), -1, dtype=np.int64)
        local = np.full((len(w), self.simplex_array.shape[1]), np.nan)
        rows = np.flatnonzero(in_simplex)
        if len(rows) and len(self):
            wr = np.clip(w[rows], 0.0, None)
            wr /= wr.sum(axis=1, keepdims=True)
            if self.hierarchy is not None and self.hierarchy.cells:
                found[rows], local[rows] = self._locate_cells(wr, tol)
            elif self.hierarchy is not None and tol <= 1e-6:
                found[rows], local[rows] = self._locate_grid(wr, tol)
            else:
                found[rows], local[rows] = self._locate_generic(wr, tol)
        return found, local

    def contains(self, weights, tol: float = DEFAULT_TOL) -> np.ndarray:
        """(k,) bool: is each weight vector inside the complex (boundaries included)."""
        return self.locate(weights, tol)[0] >= 0

    def _locate_generic(self, w: np.ndarray, tol: float, chunk: int = 2_000_000):
        k = len(w)
        n_max = self.simplex_array.shape[1]
        found = np.full(k, -1, dtype=np.int64)
        local = np.full((k, n_max), np.nan)
        for size in np.unique(self.sizes)[::-1]:
            idx = np.flatnonzero(self.sizes == size)
            verts = self.points[self.simplex_array[idx, :size]]  # (s, size, n_d)
            p0 = verts[:, 0, :]
            if size > 1:
                dmat = np.swapaxes(verts[:, 1:, :] - p0[:, None, :], 1, 2)  # (s, n_d, size-1)
                dpinv = np.linalg.pinv(dmat)  # (s, size-1, n_d)
            step = max(1, chunk // max(1, len(idx) * self.n_d * size))
            for start in range(0, k, step):
                todo = np.flatnonzero(found[start : start + step] < 0) + start
                if len(todo) == 0:
                    continue
                diff = w[todo][:, None, :] - p0[None, :, :]  # (q, s, n_d)
                if size > 1:
                    coef = np.einsum("sjn,qsn->qsj", dpinv, diff)
                    lam = np.concatenate([1.0 - coef.sum(axis=2, keepdims=True), coef], axis=2)
                    recon = np.einsum("qsj,sjn->qsn", lam, verts)
                else:
                    lam = np.ones((len(todo), len(idx), 1))
                    recon = np.broadcast_to(p0[None], diff.shape)
                resid = np.linalg.norm(recon - w[todo][:, None, :], axis=2)
                ok = (lam.min(axis=2) >= -tol) & (resid <= tol * 10 + tol)
                hit = ok.any(axis=1)
                first = np.argmax(ok, axis=1)
                rows = todo[hit]
                found[rows] = idx[first[hit]]
                local[rows, :size] = np.clip(lam[hit, first[hit]], 0.0, None)
                local[rows, :size] /= local[rows, :size].sum(axis=1, keepdims=True)
        return found, local

    def _locate_grid(self, w: np.ndarray, tol: float):

        h = self.hierarchy
        level = h.level_data()
        leaf, loc = leaf_index(w, h.dim, h.level)
        grid_ids = level.simplices[leaf]  # (k, n_d) grid point indices
        vertex_of_grid = self._vertex_of_grid
        cvert = vertex_of_grid[grid_ids]  # -1 where that grid point is not a complex vertex
        support = loc > tol
        inside = ~np.any(support & (cvert < 0), axis=1)
        simplex = np.where(inside, h.leaf_simplex[leaf], -1)
        simplex[simplex < 0] = -1
        n_max = self.simplex_array.shape[1]
        local = np.full((len(w), n_max), np.nan)
        rows = np.flatnonzero(simplex >= 0)
        if len(rows):
            sa = self.simplex_array[simplex[rows]]  # (r, n_max)
            match = sa[:, :, None] == cvert[rows][:, None, :]  # (r, n_max, n_d)
            vals = np.where(support[rows][:, None, :], loc[rows][:, None, :], 0.0)
            local[rows] = (match * vals).sum(axis=2)
            local[rows] = np.where(sa >= 0, local[rows], 0.0)
            local[rows] /= local[rows].sum(axis=1, keepdims=True)
        return simplex, local

    @cached_property
    def _cell_index(self):
        """Simplices grouped by the hierarchy leaf they lie in (CSR), and each full simplex's
        inverse vertex matrix (barycentric coordinates are w @ inverse)."""
        h = self.hierarchy
        n_leaves = len(h.level_data().simplices)
        order = np.argsort(h.leaf_of_simplex, kind="stable")
        indptr = np.searchsorted(h.leaf_of_simplex[order], np.arange(n_leaves + 1))
        if len(self) and not np.all(self.sizes == self.n_d):
            raise ValueError("a cell hierarchy needs full-dimensional simplices")
        verts = self.points[self.simplex_array] if len(self) else np.zeros((0, self.n_d, self.n_d))
        return indptr, order, np.linalg.inv(verts)

    def _locate_cells(self, w: np.ndarray, tol: float):

        h = self.hierarchy
        indptr, order, inv = self._cell_index
        leaf, _ = leaf_index(w, h.dim, h.level)
        counts = indptr[leaf + 1] - indptr[leaf]
        point = np.repeat(np.arange(len(w)), counts)
        offs = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        simplex = order[np.repeat(indptr[leaf], counts) + offs]
        lam = np.einsum("pn,pnm->pm", w[point], inv[simplex])
        ok = lam.min(axis=1) >= -max(tol, 1e-12)
        found = np.full(len(w), -1, dtype=np.int64)
        local = np.full((len(w), self.n_d), np.nan)
        # the first containing simplex of each point (pairs are grouped by point)
        hit_pt, first = np.unique(point[ok], return_index=True)
        sel = np.flatnonzero(ok)[first]
        found[hit_pt] = simplex[sel]
        lam_hit = np.clip(lam[sel], 0.0, None)
        local[hit_pt] = lam_hit / lam_hit.sum(axis=1, keepdims=True)
        return found, local

    @cached_property
    def _vertex_of_grid(self) -> np.ndarray:
        h = self.hierarchy
        n_grid = len(h.level_data().numerators)
        out = np.full(n_grid, -1, dtype=np.int64)
        out[h.grid_vertex] = np.arange(len(h.grid_vertex))
        return out

    # ------------------------------------------------------------------ plain data
    def to_dict(self) -> dict:
        """Plain JSON-able lists of the points and simplices (read back by `from_dict`)."""
        return {"points": self.points.tolist(), "simplices": [list(s) for s in self.simplices]}

    @classmethod
    def from_dict(cls, data: dict) -> SimplicialComplex:
        """The complex that `to_dict` wrote (family files store it this way)."""
        return cls(data["points"], [tuple(s) for s in data["simplices"]])
