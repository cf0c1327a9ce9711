"""Contact features of a blended drawing: how near its curves come to touching or crossing.

A blend's legality is very often about parts touching (an arm through the torso, a contour
crossing itself), and the family knows its drawings, so for any weights w it can measure that:
for each pair of curves (i, j), and each curve with itself (segments not next to each other),
a signed clearance, the least distance between the two polylines of the blend P(w), negative
where they cross (and, for a closed curve, where the other lies inside it, as the oracles'
"region" rule counts). `ContactFeatures(w)` gives tanh(clearance / scale) per feature, at a
scale tied to the drawing's size. `ContactEmbedding` puts them beside the regular simplex's
coordinates as a surrogate basis (`surrogate.embed`): the surrogate does not know which pairs
matter, it learns that from the answers.

Signed distance of two segments in the plane: when they do not meet it is the least distance
from an endpoint of one to the other; when they cross, minus that least endpoint distance (how
far an end must move to uncross). It passes through 0 as the segments touch, so it is
continuous in w. Of a pair of polylines it is the least over their segment pairs; pairs of a
curve with itself fewer than `NEAR_FRACTION` of its segments apart count only when they cross
(they are always near). The curves' pair value is then clipped at CLIP_SCALES scales.

Cost: a blend's points are linear in w, so every vector between two segments' points is one
matrix product, and their difference lies in the convex hull of the examples' corner
differences: its bounding box bounds their distance in every blend from below
(`_lower_bound_to_origin`). Segment pairs that can never come within the clip distance are
dropped once; a feature with no pair left is constant and dropped. Per blend, pairs whose
midpoints are farther apart than the clip plus their longest possible half-lengths are skipped
before the exact test. Curves share SEGMENT_BUDGET segments (a longer curve is subsampled, every
k-th point: a subsample of a blend is the blend of the subsamples). Rows are computed in chunks
of bounded size and cached by the weights' bytes (CACHE_ROWS).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..geometry.simplex import regular_simplex_embedding

#: the squashing scale, as a share of the drawing's size (root-mean-square bounding-box diagonal)
SCALE_SHARE = 0.05
#: clearances are clipped at this many scales (tanh(2) = 0.96): segment pairs never nearer are dropped
CLIP_SCALES = 2.0
#: the segments a drawing's curves are subsampled to, shared among its curves (each keeps at least
#: MIN_SEGMENTS): the cost grows with their square
SEGMENT_BUDGET = 96
MIN_SEGMENTS = 8
#: the features' amplitudes `Family(surrogate="contacts")` chooses among by leave-one-out
#: (`metric.surrogate_bases`): the features' whole share of the distance, against unit simplex edges
CONTACT_AMPLITUDES = (2.0, 4.0, 8.0, 16.0)
#: feature rows kept for weights asked again (mesh points, candidates): `ContactFeatures.__call__`
CACHE_ROWS = 100_000
#: a curve's own segment pairs nearer along it than this share of its segments count only when they cross
NEAR_FRACTION = 0.125
#: weights x segment pairs per chunk (bounds memory to a few tens of MB)
CHUNK = 1 << 17


def _lower_bound_to_origin(vectors: np.ndarray) -> np.ndarray:
    """(P,) distance from the origin to the bounding box of each set of (P, m, 2) vectors."""
    lo, hi = vectors.min(axis=1), vectors.max(axis=1)
    gap = np.maximum(np.maximum(lo, -hi), 0.0)
    return np.hypot(gap[:, 0], gap[:, 1])


def _point_segment2(ux, uy, vx, vy) -> np.ndarray:
    """Squared distance from a point to a segment, given u = point - segment start and v = the
    segment's vector by components (arrays of one shape)."""
    vv = vx * vx + vy * vy
    t = np.clip((ux * vx + uy * vy) / np.where(vv > 0.0, vv, 1.0), 0.0, 1.0)
    dx, dy = ux - t * vx, uy - t * vy
    return dx * dx + dy * dy


def _signed_from_vectors(u0, u1, va, vb) -> np.ndarray:
    """Signed distance of segments a0-a1 and b0-b1 given u0 = b0 - a0, u1 = b1 - a0, va = a1 - a0,
    vb = b1 - b0, each an (x, y) pair of arrays of one shape (see `signed_segment_distance`)."""
    (u0x, u0y), (u1x, u1y), (vax, vay), (vbx, vby) = u0, u1, va, vb
    d2 = np.minimum(
        np.minimum(_point_segment2(u0x, u0y, vax, vay), _point_segment2(u1x, u1y, vax, vay)),
        np.minimum(_point_segment2(-u0x, -u0y, vbx, vby), _point_segment2(vax - u0x, vay - u0y, vbx, vby)),
    )
    # each segment's ends on opposite sides of the other's line: a proper crossing
    o1, o2 = vax * u0y - vay * u0x, vax * u1y - vay * u1x
    o3, o4 = vby * u0x - vbx * u0y, vbx * (vay - u0y) - vby * (vax - u0x)
    crossing = (o1 * o2 < 0.0) & (o3 * o4 < 0.0)
    d = np.sqrt(d2)
    return np.where(crossing, -d, d)


def signed_segment_distance(a0, a1, b0, b1) -> np.ndarray:
    """Signed distance of segments a0-a1 and b0-b1 ((..., 2) arrays): their distance when
    they do not cross, minus the least endpoint-to-other-segment distance when they do."""
    a0, a1, b0, b1 = (np.asarray(v, dtype=np.float64) for v in (a0, a1, b0, b1))
    return _signed_from_vectors(*(((v[..., 0], v[..., 1])) for v in (b0 - a0, b1 - a0, a1 - a0, b1 - b0)))


def _inside(points: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """(k,) True where each point (k, 2) lies inside its closed polygon (k, m, 2), even-odd rule."""
    x, y = points[:, None, 0], points[:, None, 1]
    x0, y0 = ring[..., 0], ring[..., 1]
    x1, y1 = np.roll(x0, -1, axis=1), np.roll(y0, -1, axis=1)
    straddles = (y0 > y) != (y1 > y)
    dy = np.where(straddles, y1 - y0, 1.0)
    x_cross = x0 + (y - y0) * (x1 - x0) / dy
    return (straddles & (x < x_cross)).sum(axis=1) % 2 == 1


def _subsample(counts: list[int], closed: list[bool]) -> tuple[list[np.ndarray], np.ndarray, list[int]]:
    """Each curve's kept point indices (every k-th, an open curve's last kept), the segments as
    (S, 2) indices into the kept points, and each curve's segment count (SEGMENT_BUDGET shared)."""
    offsets = np.concatenate([[0], np.cumsum(counts)])
    most = max(MIN_SEGMENTS, SEGMENT_BUDGET // len(counts))
    keep, segs, n_segs, base = [], [], [], 0
    for c, (count, ring) in enumerate(zip(counts, closed)):
        step = max(1, -(-(count if ring else count - 1) // most))
        idx = np.arange(0, count, step)
        if not ring and idx[-1] != count - 1:
            idx = np.append(idx, count - 1)
        keep.append(offsets[c] + idx)
        m = len(idx)
        ends = np.arange(m) if ring else np.arange(m - 1)
        segs.append(np.c_[base + ends, base + (ends + 1) % m])
        n_segs.append(len(ends))
        base += m
    return keep, np.concatenate(segs), n_segs


def _candidate_pairs(starts, n_segs, closed, i: int, j: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segment pairs (s, t) of curves i and j, and which are near along one curve (i == j: pairs
    not sharing a point, each once; near: fewer than NEAR_FRACTION of its segments apart)."""
    grid = np.meshgrid(np.arange(starts[i], starts[i + 1]), np.arange(starts[j], starts[j + 1]), indexing="ij")
    s, t = grid[0].ravel(), grid[1].ravel()
    if i != j:
        return s, t, np.zeros(len(s), dtype=bool)
    m = n_segs[i]
    gap = np.abs(s - t)
    if closed[i]:
        gap = np.minimum(gap, m - gap)
    keep = (s < t) & (gap >= 2)  # neighbours share a point
    s, t, gap = s[keep], t[keep], gap[keep]
    return s, t, gap < max(2, int(np.ceil(NEAR_FRACTION * m)))


class ContactFeatures:
    """Signed clearances of a family's blends, squashed: `self(weights)` -> (k, n_features).

    points: (n, N, 2) example points; counts, closed: the curves (point counts, closed flags).
    `names` says which curves each feature is about ((i, j), i == j for a curve with itself).
    """

    def __init__(self, points: np.ndarray, counts: Sequence[int], closed: Sequence[bool]):
        pts = np.asarray(points, dtype=np.float64)
        counts, closed = [int(c) for c in counts], [bool(c) for c in closed]
        if pts.ndim != 3 or pts.shape[2] != 2 or pts.shape[1] != sum(counts) or len(closed) != len(counts):
            raise ValueError(
                f"points must be (n, {sum(counts)}, 2) for curves of point counts {counts} "
                f"(closed {closed}), got shape {pts.shape}"
            )
        self.n = len(pts)
        self._keys = np.zeros(0, dtype=np.dtype((np.void, 8 * self.n)))
        size = np.sqrt(np.mean([np.sum((p.max(axis=0) - p.min(axis=0)) ** 2) for p in pts]))
        if not np.isfinite(size) or size <= 0.0:
            raise ValueError("the example drawings have no extent: no scale for contact features")
        self.scale = SCALE_SHARE * float(size)
        self.clip = CLIP_SCALES * self.scale
        keep, seg, n_segs = _subsample(counts, closed)
        self.kept = np.concatenate(keep)  # indices into the drawing's points
        self._kept_start = np.concatenate([[0], np.cumsum([len(k) for k in keep])])  # each curve's first
        self.examples = pts[:, self.kept]  # (n, M, 2) the subsampled example points
        self._seg = seg
        self.names: list[tuple[int, int]] = []  # the curves (i, j) of each feature
        self._contain: list[tuple[int, int, int]] = []  # (feature, inner curve, outer curve)
        parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # per feature: segments s, t, near
        starts = np.concatenate([[0], np.cumsum(n_segs)])
        for i in range(len(counts)):
            for j in range(i, len(counts)):
                s, t, near = _candidate_pairs(starts, n_segs, closed, i, j)
                useful = self._useful(s, t, near) if len(s) else near
                if not useful.any():
                    continue  # never within the clip distance (or never crossing): a constant feature
                feature = len(self.names)
                self.names.append((i, j))
                parts.append((s[useful], t[useful], near[useful]))
                self._contain += [(feature, a, b) for a, b in ((i, j), (j, i)) if i != j and closed[b]]
        self._s = np.concatenate([p[0] for p in parts]) if parts else np.zeros(0, dtype=np.int64)
        self._t = np.concatenate([p[1] for p in parts]) if parts else np.zeros(0, dtype=np.int64)
        self._neg = np.concatenate([p[2] for p in parts]) if parts else np.zeros(0, dtype=bool)
        self._f = np.repeat(np.arange(len(parts)), [len(p[0]) for p in parts]).astype(np.int64)
        self._values = np.zeros((0, self.n_features))
        ex = self.examples
        a0, a1 = ex[:, seg[self._s, 0]], ex[:, seg[self._s, 1]]  # (n, P, 2)
        b0, b1 = ex[:, seg[self._t, 0]], ex[:, seg[self._t, 1]]
        # (n, 2P) maps w -> b0 - a0, b1 - a0, a1 - a0, b1 - b0 (x columns, then y)
        self._linear = [np.concatenate([v[..., 0], v[..., 1]], axis=1) for v in (b0 - a0, b1 - a0, a1 - a0, b1 - b0)]
        mid = 0.5 * (b0 + b1 - a0 - a1)
        self._mid = np.concatenate([mid[..., 0], mid[..., 1]], axis=1)
        half = 0.5 * (np.linalg.norm(a1 - a0, axis=2).max(axis=0) + np.linalg.norm(b1 - b0, axis=2).max(axis=0))
        # near pairs of a curve with itself count only when they cross (distance 0)
        self._reach2 = (half + np.where(self._neg, 0.0, self.clip)) ** 2

    def _useful(self, s: np.ndarray, t: np.ndarray, near: np.ndarray) -> np.ndarray:
        """Segment pairs some blend brings within the clip distance (near pairs: to crossing)."""
        a, b = self.examples[:, self._seg[s]], self.examples[:, self._seg[t]]  # (n, P, 2 ends, 2)
        # the corner differences of the two segments in every example: (P, 4n, 2)
        diff = (a[:, :, :, None, :] - b[:, :, None, :, :]).transpose(1, 0, 2, 3, 4).reshape(len(s), -1, 2)
        bound = _lower_bound_to_origin(diff)
        return np.where(near, bound == 0.0, bound < self.clip)

    @property
    def n_features(self) -> int:
        return len(self.names)

    @property
    def n_pairs(self) -> int:
        """Segment pairs measured per blend (after the static prefilter)."""
        return len(self._s)

    def polylines(self, weights: np.ndarray) -> np.ndarray:
        """(k, M, 2) the subsampled points of the blends (what the features measure)."""
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        return np.einsum("kn,nmc->kmc", w, self.examples)

    def clearances(self, weights: np.ndarray) -> np.ndarray:
        """(k, n_features) signed clearances (clipped at `clip`), before squashing."""
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        if w.ndim != 2 or w.shape[1] != self.n:
            raise ValueError(f"weights must be (k, {self.n}), got shape {np.shape(weights)}")
        out = np.empty((len(w), self.n_features))
        rows = max(1, CHUNK // max(1, self.n_pairs))
        for lo in range(0, len(w), rows):
            out[lo : lo + rows] = self._clearances(w[lo : lo + rows])
        return out

    def _clearances(self, w: np.ndarray) -> np.ndarray:
        k, p = len(w), self.n_pairs
        value = np.full((k, self.n_features), self.clip)
        if not self.n_features:
            return value
        # a pair's midpoints differ by w @ mid; its segments are at most `_reach` long in half
        # (a blend's segment is no longer than the examples' longest): pairs farther apart skip
        mid = w @ self._mid
        near = mid[:, :p] ** 2 + mid[:, p:] ** 2 < self._reach2[None, :]
        rows, cols = np.nonzero(near)
        if len(rows):
            flat = rows * (2 * p) + cols
            # the vectors are linear in w: one product each, then the near pairs' entries
            u0, u1, va, vb = ((w @ m).ravel() for m in self._linear)  # x in the first P columns, y after
            d = _signed_from_vectors(*((v[flat], v[flat + p]) for v in (u0, u1, va, vb)))
            d = np.where(self._neg[cols] & (d > 0.0), self.clip, d)  # near pairs count only crossing
            # (row, feature) groups are runs: nonzero is row-major and pairs are sorted by feature
            group = rows * self.n_features + self._f[cols]
            starts = np.flatnonzero(np.r_[True, group[1:] != group[:-1]])
            value.ravel()[group[starts]] = np.minimum(np.minimum.reduceat(d, starts), self.clip)
        if self._contain:
            # apart, but the first point of one inside the other (closed) curve: negative too
            pts = self.polylines(w)
            rings: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
            for feature, inner, outer in self._contain:
                if outer not in rings:
                    ring = pts[:, self._kept_start[outer] : self._kept_start[outer + 1]]
                    rings[outer] = (ring, ring.min(axis=1), ring.max(axis=1))
                ring, lo, hi = rings[outer]
                first = pts[:, self._kept_start[inner]]
                todo = np.flatnonzero((value[:, feature] > 0.0) & (first >= lo).all(axis=1) & (first <= hi).all(axis=1))
                if len(todo):
                    value[todo[_inside(first[todo], ring[todo])], feature] *= -1.0
        return value

    def clear_cache(self) -> None:
        """Forget the cached feature rows (they are a function of the weights only: for timings)."""
        self._keys, self._values = self._keys[:0], self._values[:0]

    def __call__(self, weights: np.ndarray) -> np.ndarray:
        """(k, n_features) tanh(clearance / scale): in (-1, 1), 0 where curves touch.

        Rows for weights seen before come from a cache (the surrogate asks about the same mesh
        points and candidates after every answer); keys are the weights' exact bytes."""
        w = np.ascontiguousarray(np.atleast_2d(np.asarray(weights, dtype=np.float64)))
        if w.ndim != 2 or w.shape[1] != self.n:
            raise ValueError(f"weights must be (k, {self.n}), got shape {np.shape(weights)}")
        keys = w.view(np.dtype((np.void, 8 * self.n))).ravel()
        out = np.empty((len(w), self.n_features))
        hit = np.zeros(len(w), dtype=bool)
        if len(self._keys):
            pos = np.minimum(np.searchsorted(self._keys, keys), len(self._keys) - 1)
            hit = self._keys[pos] == keys
            out[hit] = self._values[pos[hit]]
        miss = np.flatnonzero(~hit)
        if len(miss):
            new_keys, first = np.unique(keys[miss], return_index=True)
            new = np.tanh(self.clearances(w[miss[first]]) / self.scale)
            out[miss] = new[np.searchsorted(new_keys, keys[miss])]
            if len(self._keys) + len(new_keys) > CACHE_ROWS:
                self._keys, self._values = self._keys[:0], self._values[:0]
            all_keys = np.concatenate([self._keys, new_keys])
            order = np.argsort(all_keys, kind="stable")
            self._keys, self._values = all_keys[order], np.concatenate([self._values, new])[order]
        return out


class ContactEmbedding:
    """A surrogate basis (`surrogate.embed`): [regular-simplex coordinates, a * features / sqrt(p)]
    for p contact features, so `amplitude` a is the features' whole share of the distance."""

    def __init__(self, features: ContactFeatures, amplitude: float):
        if not amplitude > 0.0:
            raise ValueError(f"amplitude must be > 0, got {amplitude}")
        self.features = features
        self.amplitude = float(amplitude)
        self._simplex = regular_simplex_embedding(features.n)
        self._factor = self.amplitude / np.sqrt(max(1, features.n_features))

    def __call__(self, weights: np.ndarray) -> np.ndarray:
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        return np.hstack([w @ self._simplex, self._factor * self.features(w)])

    def __repr__(self) -> str:
        return f"ContactEmbedding({self.features.n_features} features, amplitude {self.amplitude})"
