"""Local conforming refinement of the Freudenthal hierarchy where the legal boundary is.

Uniform levels spend points on the interior: for 5 drawings level 5 has 58,905 points, almost
all far from the boundary. Here a coarse Freudenthal level (its leaves are Kuhn simplices) is
refined only in the leaves whose vertex labels disagree, by Maubach's newest-vertex bisection
(Maubach 1995; Traxler 1997): a leaf (x_0, ..., x_d) with tag k is cut at the midpoint z of
its edge x_0 x_k into (x_0, ..., x_{k-1}, z, x_{k+1}, ..., x_d) and (x_1, ..., x_k, z,
x_{k+1}, ..., x_d), both with tag k - 1 (or d after 1). d bisections of a Kuhn simplex give
its 2^d Freudenthal children, so a bisected region is the next uniform level there.

Conformity. A bisection leaves a hanging vertex on the faces it shares with neighbours that
were not cut on the same edge. Every hanging vertex is the midpoint of an edge of the leaf it
hangs on (the leaves shared whole faces before the cut), so the closure is a loop: bisect
every leaf that has a mesh vertex at one of its edge midpoints, until none has. On Kuhn
meshes Maubach's rule makes this end, and the result is conforming (every (d-1)-face shared
by at most two leaves, no vertex inside another leaf's face); tests check it.

Points are stored exactly as integer numerators over 2**bits (`ID_BITS`), and a point's
integer code (its first d numerators in mixed radix) is its identity: the same point gets
the same code however it was reached, so the mesh is a deterministic function of the labels.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..geometry.subdivision import subdivision_level

#: numerator bits of refined points per dimension d: codes stay below 2**51 (exact in a JSON
#: number and in JavaScript), so the deepest uniform-equivalent level is 16 / 12 / 10
ID_BITS = {1: 24, 2: 24, 3: 16, 4: 12, 5: 10}
#: the closure's prefilter of suspect points (a power of two)
BITMAP_SIZE = 1 << 18
#: at most this many closure rounds per bisection (Maubach's closure needs about d per level)
MAX_CLOSURE_ROUNDS = 200


def point_codes(numerators: np.ndarray, bits: int) -> np.ndarray:
    """(k,) int64 code of each row of (k, n) numerators over 2**bits (mixed radix 2**bits + 1)."""
    radix = (1 << bits) + 1
    code = np.zeros(len(numerators), dtype=np.int64)
    for i in range(numerators.shape[1] - 1):
        code = code * radix + numerators[:, i]
    return code


def decode_points(codes: np.ndarray, n: int, bits: int) -> np.ndarray:
    """Inverse of `point_codes`: (k,) codes -> (k, n) numerators (the last = 2**bits - the rest)."""
    radix = (1 << bits) + 1
    codes = np.asarray(codes, dtype=np.int64).copy()
    out = np.zeros((len(codes), n), dtype=np.int64)
    for i in range(n - 2, -1, -1):
        codes, out[:, i] = np.divmod(codes, radix)
    out[:, n - 1] = (1 << bits) - out[:, : n - 1].sum(axis=1)
    return out


@lru_cache(maxsize=8)
def _edge_pairs(n: int) -> np.ndarray:
    return np.array(list(itertools.combinations(range(n), 2)), dtype=np.int64).reshape(-1, 2)


@dataclass
class RefinedMesh:
    """A conforming mesh of the (n-1)-simplex: a Freudenthal level bisected locally.

    numerators: (p, n) int64 weights times 2**bits; codes: (p,) their codes (`point_codes`);
    leaves: (L, n) vertex rows in Maubach order; tag: (L,) the next bisection's edge x_0 x_tag;
    base: (L,) the leaf of `subdivision_level(d, base_level)` each leaf lies in;
    generation: (L,) bisections below that base leaf.
    """

    d: int
    bits: int
    base_level: int
    numerators: np.ndarray
    codes: np.ndarray
    leaves: np.ndarray
    tag: np.ndarray
    base: np.ndarray
    generation: np.ndarray

    @property
    def n(self) -> int:
        return self.d + 1

    @property
    def weights(self) -> np.ndarray:
        return self.numerators / float(1 << self.bits)

    @classmethod
    def uniform(cls, d: int, level: int) -> RefinedMesh:
        """The Freudenthal level `level` itself (its leaf rows are already in Kuhn path order)."""
        bits = ID_BITS[d]
        if level > bits:
            raise ValueError(f"base level {level} is deeper than the {bits} levels refined points can hold")
        lv = subdivision_level(d, level)
        num = lv.numerators << (bits - level)
        codes = point_codes(num, bits)
        n_leaves = len(lv.simplices)
        return cls(
            d=d,
            bits=bits,
            base_level=level,
            numerators=num,
            codes=codes,
            leaves=lv.simplices.copy(),
            tag=np.full(n_leaves, d, dtype=np.int64),
            base=np.arange(n_leaves, dtype=np.int64),
            generation=np.zeros(n_leaves, dtype=np.int64),
        )

    def copy(self) -> RefinedMesh:
        """An independent copy (bisection writes the leaf arrays in place)."""
        return RefinedMesh(
            d=self.d,
            bits=self.bits,
            base_level=self.base_level,
            numerators=self.numerators,
            codes=self.codes,
            leaves=self.leaves.copy(),
            tag=self.tag.copy(),
            base=self.base,
            generation=self.generation.copy(),
        )

    # ------------------------------------------------------------------ lookups
    def _sorted(self):
        cache = self.__dict__.get("_sorted_cache")
        if cache is None or len(cache[0]) != len(self.codes):
            order = np.argsort(self.codes, kind="stable")
            cache = self.__dict__["_sorted_cache"] = (self.codes[order], order)
        return cache

    def find(self, codes: np.ndarray) -> np.ndarray:
        """Point index of each code, -1 where the mesh has no such point."""
        sc, order = self._sorted()
        pos = np.minimum(np.searchsorted(sc, codes), len(sc) - 1)
        return np.where(sc[pos] == codes, order[pos], -1)

    def _add_points(self, num: np.ndarray) -> np.ndarray:
        """Indices of the points with these numerators, appending the ones not yet in the mesh."""
        codes = point_codes(num, self.bits)
        uniq, first, inverse = np.unique(codes, return_index=True, return_inverse=True)
        idx = self.find(uniq)
        new = idx < 0
        idx[new] = len(self.codes) + np.arange(int(new.sum()))
        self.numerators = np.concatenate([self.numerators, num[first[new]]])
        self.codes = np.concatenate([self.codes, uniq[new]])
        return idx[inverse.reshape(-1)]

    def _parity(self) -> np.ndarray:
        """(p,) each point's numerators' parities as bits (cached, extended as points are added)."""
        cache = self.__dict__.get("_parity_cache")
        if cache is None or len(cache) != len(self.codes):
            start = 0 if cache is None else len(cache)
            new = ((self.numerators[start:] & 1) << np.arange(self.n)).sum(axis=1)
            cache = self.__dict__["_parity_cache"] = new if cache is None else np.concatenate([cache, new])
        return cache

    def edge_midpoints(self, rows: np.ndarray | None = None) -> np.ndarray:
        """(L, E) codes of the midpoints of every edge of the leaves (E = n (n-1) / 2); -1 for an
        edge at the finest resolution. Codes are linear in the numerators, so a midpoint's code
        is the mean of its ends' codes, defined where the ends agree in every numerator's parity."""
        leaves = self.leaves if rows is None else self.leaves[rows]
        pairs = _edge_pairs(self.n)
        parity = self._parity()[leaves]  # (L, n)
        codes = self.codes[leaves]
        a, b = pairs[:, 0], pairs[:, 1]
        return np.where(parity[:, a] == parity[:, b], (codes[:, a] + codes[:, b]) >> 1, -1)

    # ------------------------------------------------------------------ bisection
    def bisect(self, rows: np.ndarray) -> np.ndarray:
        """Bisect the leaves `rows` (Maubach's rule); children replace each leaf in place and at
        the end. Returns the vertices of the leaves bisected."""
        rows = np.unique(np.asarray(rows, dtype=np.int64))
        self.last_new = np.zeros(0, dtype=np.int64)
        if not len(rows):
            return np.zeros(0, dtype=np.int64)
        leaves, tag = self.leaves[rows], self.tag[rows]
        k_rows = np.arange(len(rows))
        x0 = leaves[:, 0]
        xk = leaves[k_rows, tag]
        s = self.numerators[x0] + self.numerators[xk]
        if (s & 1).any():
            raise ValueError(f"refinement is at its finest resolution (2^-{self.bits}); no deeper bisection")
        before = len(self.codes)
        z = self._add_points(s >> 1)
        self.last_new = self.codes[before:]  # codes of the points this bisection added
        n = self.n
        col = np.arange(n)[None, :]
        t = tag[:, None]
        # child 1: x_0..x_{k-1}, z, x_{k+1}..x_d; child 2: x_1..x_k, z, x_{k+1}..x_d
        c1 = np.where(col == t, z[:, None], leaves)
        shifted = np.concatenate([leaves[:, 1:], leaves[:, :1]], axis=1)  # x_1..x_d, x_0
        c2 = np.where(col < t, shifted, leaves)
        c2 = np.where(col == t, z[:, None], c2)
        new_tag = np.where(tag > 1, tag - 1, self.d)
        self.leaves[rows] = c1
        self.tag[rows] = new_tag
        self.generation[rows] += 1
        self.leaves = np.concatenate([self.leaves, c2])
        self.tag = np.concatenate([self.tag, new_tag])
        self.base = np.concatenate([self.base, self.base[rows]])
        self.generation = np.concatenate([self.generation, self.generation[rows]])
        return np.unique(leaves)

    def hanging(self, near: np.ndarray | None = None, suspects: np.ndarray | None = None) -> np.ndarray:
        """Leaves with a mesh vertex at the midpoint of one of their edges (not conforming).

        near (vertex indices): only leaves with one of those vertices are looked at; suspects
        (point codes): only those points are looked for (all of the mesh's when None)."""
        return self._hanging(near, suspects)[0]

    def _hanging(self, near, suspects) -> tuple[np.ndarray, np.ndarray]:
        """(hanging leaves, codes of the vertices hanging on them)."""
        rows = None
        if near is not None:
            mark = np.zeros(len(self.codes), dtype=bool)
            mark[near] = True
            rows = np.flatnonzero(mark[self.leaves].any(axis=1))
        mids = self.edge_midpoints(rows)
        if suspects is None:
            hit = self.find(np.maximum(mids.reshape(-1), 0)).reshape(mids.shape) >= 0
        else:
            suspects = np.unique(suspects)
            if not len(suspects):
                return np.zeros(0, dtype=np.int64), suspects
            # a bitmap of the suspects' low bits rules out almost every midpoint without a search
            bitmap = np.zeros(BITMAP_SIZE, dtype=bool)
            bitmap[suspects & (BITMAP_SIZE - 1)] = True
            hit = bitmap[mids & (BITMAP_SIZE - 1)]
            maybe = np.flatnonzero(hit)
            pos = np.minimum(np.searchsorted(suspects, mids.flat[maybe]), len(suspects) - 1)
            hit.flat[maybe] = suspects[pos] == mids.flat[maybe]
        hit &= mids >= 0
        bad = hit.any(axis=1)
        return (np.flatnonzero(bad) if rows is None else rows[bad]), np.unique(mids[hit])

    def conform(self, near: np.ndarray | None = None, suspects: np.ndarray | None = None) -> int:
        """Bisect leaves with hanging vertices until there are none; returns the rounds taken.

        `near`: the vertices of the leaves bisected last (a hanging vertex can only sit on a
        leaf holding both ends of the edge it halves, which were vertices of a bisected leaf).
        `suspects`: codes of the points that can hang (the points the last bisection added, on a
        mesh conforming before it). Only those can hang afterwards, and after each round only
        the ones still found hanging and the round's new points: a point that hung on no leaf
        hangs on none of their children, which lie inside their parents."""
        for rounds in range(MAX_CLOSURE_ROUNDS):
            bad, hung = self._hanging(near, suspects)
            if not len(bad):
                return rounds
            near = self.bisect(bad)
            if suspects is not None:
                suspects = np.concatenate([hung, self.last_new])
        raise RuntimeError(f"refinement closure did not end in {MAX_CLOSURE_ROUNDS} rounds")

    def refine(self, rows: np.ndarray) -> None:
        """Bisect `rows` of a conforming mesh, then restore conformity."""
        near = self.bisect(rows)
        self.conform(near, self.last_new)

    # ------------------------------------------------------------------ checks
    def volumes(self) -> np.ndarray:
        """(L,) d-volume of each leaf in staircase coordinates (the simplex has volume 1/d!)."""
        y = np.cumsum(self.weights[self.leaves][:, :, ::-1], axis=2)[:, :, ::-1][:, :, 1:]  # (L, n, d)
        e = y[:, 1:, :] - y[:, :1, :]
        return np.abs(np.linalg.det(e)) / math.factorial(self.d)


#: `refine_boundary(fill=True)`: a last, partial round bisects this share of the room left (its
#: closure bisects neighbours too), and stops once that is fewer than FILL_MIN leaves
FILL_SHARE = 1 / 6
FILL_MIN = 64


def refine_boundary(
    mesh: RefinedMesh,
    label_of,
    max_leaves: int,
    max_generation: int,
    labels: np.ndarray | None = None,
    fill: bool = False,
) -> RefinedMesh:
    """Bisect the leaves whose vertices' labels disagree, generation by generation, while the mesh
    stays under `max_leaves` leaves and the leaves under `max_generation` bisections.

    label_of(indices) -> labels of mesh points (asked only for points not labelled yet): bool, or
    values, legal where > 0. Each round bisects every mixed leaf of the coarsest generation present
    among them once (a front that deepens evenly), then closes; it stops before a round that would
    pass max_leaves. With `fill`, that round is then taken in part instead, in rounds of
    FILL_SHARE of the room left: the mixed leaves of that generation whose vertex value nearest 0
    is smallest first (the mesh ends about at max_leaves; its closure may pass it by a few per cent).
    labels: the labels of the mesh's points when known (a copy of a mesh this refined with a
    smaller budget and no fill: the rounds go on from where that one stopped, with the same result
    as starting afresh).
    """
    if labels is None:
        labels = label_of(np.arange(len(mesh.codes)))
    values = _as_values(labels)
    while True:
        lab = values[mesh.leaves] > 0
        mixed = lab.any(axis=1) & ~lab.all(axis=1) & (mesh.generation < max_generation)
        if not mixed.any():
            return mesh
        g = mesh.generation[mixed].min()
        rows = np.flatnonzero(mixed & (mesh.generation == g))
        if len(mesh.leaves) + 2 * len(rows) > max_leaves:
            room = int((max_leaves - len(mesh.leaves)) * FILL_SHARE)
            if not fill or room < FILL_MIN:
                return mesh
            nearest = np.abs(values[mesh.leaves[rows]]).min(axis=1)
            rows = rows[np.argsort(nearest, kind="stable")[:room]]
        before = len(mesh.codes)
        mesh.refine(rows)
        if len(mesh.codes) > before:
            values = np.concatenate([values, _as_values(label_of(np.arange(before, len(mesh.codes))))])


def _as_values(labels) -> np.ndarray:
    """Labels as values: bool +-1, numbers as they are (legal where > 0)."""
    labels = np.asarray(labels)
    return np.where(labels, 1.0, -1.0) if labels.dtype == bool else labels.astype(np.float64)
