"""Legality oracles for the bundled example sets: simple curves, curves kept apart.

A ``CurveRule`` names which curves must stay simple and which pairs of curves must
stay apart. It answers for one drawing (``check``, plain shapely geometry objects) and
for a batch of blended point arrays (``check_batch``, shapely 2's array functions
over every sample at once, with a bounding-box prefilter so that only pairs that can
meet reach GEOS). The two paths are written independently so they can test each other.

Meanings, for curve i and j (touching always counts as meeting):
- simple, closed curve: its ring does not cross or touch itself (``LinearRing.is_simple``);
  open curve: the polyline does not (``LineString.is_simple``).
- apart, ``mode="region"``: a closed curve stands for the region it bounds, an open
  one for its line; they meet if the outlines/lines intersect or one lies inside the
  other (tested with its first point). ``mode="boundary"``: only the outlines/lines
  are compared (the rule of the packaged font labels).
- min_abs_area: a closed curve whose |signed area| is at most this is illegal.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LinearRing, LineString, Point, Polygon

from ..geometry.drawing import Drawing


@dataclass(frozen=True)
class CurveRule:
    """Which curves must be simple and which pairs must not meet (see module docstring)."""

    counts: tuple[int, ...]
    closed: tuple[bool, ...]
    simple: tuple[int, ...] = ()
    apart: tuple[tuple[int, int], ...] = ()
    mode: str = "region"
    min_abs_area: float | None = None
    y_sign: float = 1.0  # -1: the rule applies to the drawing mirrored in y (exact: only a sign flip)
    offsets: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        n = len(self.counts)
        if len(self.closed) != n:
            raise ValueError(f"rule has {n} curve counts but {len(self.closed)} closed flags")
        if self.mode not in ("region", "boundary"):
            raise ValueError(f"mode must be 'region' or 'boundary', got {self.mode!r}")
        for i in list(self.simple) + [c for pair in self.apart for c in pair]:
            if not 0 <= i < n:
                raise ValueError(f"rule names curve {i}, but the drawings have {n} curves")
        for i, j in self.apart:
            if i == j:
                raise ValueError(f"rule pair ({i}, {j}) names one curve twice")
        object.__setattr__(self, "offsets", np.concatenate([[0], np.cumsum(self.counts)]).astype(np.int64))

    # ------------------------------------------------------------------ one drawing
    def _check_topology(self, drawing: Drawing):
        if tuple(drawing.counts) != self.counts or tuple(drawing.closed) != self.closed:
            raise ValueError(
                f"drawing has curves with point counts {drawing.counts} (closed {drawing.closed}); this "
                f"oracle is for point counts {list(self.counts)} (closed {list(self.closed)})"
            )

    def check(self, drawing: Drawing) -> bool:
        """True if ``drawing`` is legal, with one shapely geometry per curve."""
        self._check_topology(drawing)
        curves = [np.column_stack([c[:, 0], self.y_sign * c[:, 1]]) for c in drawing.curves]
        geoms = [LinearRing(c) if closed else LineString(c) for c, closed in zip(curves, self.closed)]
        for i in self.simple:
            if not geoms[i].is_simple:
                return False
        polygons = {}

        def polygon(c: int) -> Polygon:
            if c not in polygons:
                polygons[c] = Polygon(curves[c])
            return polygons[c]

        if self.min_abs_area is not None:
            for c, closed in enumerate(self.closed):
                if closed and abs(polygon(c).area) <= self.min_abs_area:
                    return False
        for i, j in self.apart:
            if geoms[i].intersects(geoms[j]):
                return False
            if self.mode == "region":
                for a, b in ((i, j), (j, i)):
                    if self.closed[b] and polygon(b).intersects(Point(curves[a][0])):
                        return False
        return True

    # ------------------------------------------------------------------ batches
    def check_batch(self, points) -> np.ndarray:
        """(k,) bool legality of k blended drawings given as a (k, N, 2) array of points."""
        pts = np.asarray(points, dtype=np.float64)
        if pts.ndim == 2:
            pts = pts[None]
        n_total = int(self.offsets[-1])
        if pts.ndim != 3 or pts.shape[1:] != (n_total, 2):
            raise ValueError(f"expected a (k, {n_total}, 2) array of points, got shape {np.shape(points)}")
        if self.y_sign != 1.0:
            pts = pts * np.array([1.0, self.y_sign])
        k = len(pts)
        legal = np.ones(k, dtype=bool)
        if k == 0:
            return legal
        needed = sorted(set(self.simple) | {c for pair in self.apart for c in pair})
        geoms = {c: self._geoms(pts, c) for c in needed}
        for i in self.simple:
            legal &= shapely.is_simple(geoms[i])
        if self.min_abs_area is not None:
            for c in range(len(self.counts)):
                if self.closed[c]:
                    legal &= np.abs(_shoelace(self._curve(pts, c))) > self.min_abs_area
        boxes = {c: _boxes(self._curve(pts, c)) for c in needed}
        for i, j in self.apart:
            todo = np.flatnonzero(legal & _boxes_overlap(boxes[i], boxes[j]))
            if len(todo) == 0:
                continue
            hit = shapely.intersects(geoms[i][todo], geoms[j][todo])
            if self.mode == "region":
                for a, b in ((i, j), (j, i)):
                    if self.closed[b]:
                        first = self._curve(pts, a)[todo, 0]
                        poly = shapely.polygons(geoms[b][todo])
                        hit |= shapely.intersects_xy(poly, first[:, 0], first[:, 1])
            legal[todo[hit]] = False
        return legal

    def _curve(self, pts: np.ndarray, c: int) -> np.ndarray:
        return pts[:, self.offsets[c] : self.offsets[c + 1]]

    def _geoms(self, pts: np.ndarray, c: int) -> np.ndarray:
        curve = self._curve(pts, c)
        k, n = curve.shape[:2]
        ids = np.repeat(np.arange(k), n)
        maker = shapely.linearrings if self.closed[c] else shapely.linestrings
        return maker(curve.reshape(-1, 2), indices=ids)


def _shoelace(curves: np.ndarray) -> np.ndarray:
    """Signed areas of closed polylines given as (k, n, 2)."""
    x, y = curves[..., 0], curves[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)


def _boxes(curves: np.ndarray) -> np.ndarray:
    return np.concatenate([curves.min(axis=1), curves.max(axis=1)], axis=1)


def _boxes_overlap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    # Closed intervals, so boxes that only touch still go on to the exact test.
    return (a[:, 0] <= b[:, 2]) & (b[:, 0] <= a[:, 2]) & (a[:, 1] <= b[:, 3]) & (b[:, 1] <= a[:, 3])


def all_pairs(a: Sequence[int], b: Sequence[int] | None = None) -> tuple[tuple[int, int], ...]:
    """Every unordered pair within ``a`` (b None) or between ``a`` and ``b``."""
    if b is None:
        a = list(a)
        return tuple((a[i], a[j]) for i in range(len(a)) for j in range(i + 1, len(a)))
    return tuple((i, j) for i in a for j in b if i != j)
