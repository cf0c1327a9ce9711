"""The glyph rule: which blends of a glyph's masters are legal.

Type designers keep overlaps in variable fonts on purpose: a contour that crosses itself (Inter's
``e`` and ``R``, Recursive's ``g`` and ``S`` are one self-crossing contour each), contours that
overlap (a stem over a bowl), contours collapsed to zero area at one end of an axis (Material
Symbols' fill parts at FILL = 0). A rule that asks every contour to be a simple ring of nonzero
area calls most real masters illegal. ``GlyphRule`` therefore has two readings, both decided on
the first master and applied to every blend:

``designed=False`` (the rule of the packaged Roboto Flex labels and of the glyph example sets):
    every contour is a simple ring (it does not cross or touch itself) of |area| > ``min_area``,
    and contours whose outlines are apart in the first master stay apart.

``designed=True`` (the default): what the first master already has is designed, and only
changes are illegal:
    - a contour that is simple in the first master must stay simple (a self-crossing one may
      keep crossing itself: it is not checked);
    - a contour of |area| > ``min_area`` in the first master must keep it (one that is collapsed
      there may open or stay collapsed, and its pairs with other contours are not ruled: it has
      no shape there to be apart from or to overlap with);
    - contours apart in the first master stay apart (an overlap appears: illegal), and contours
      whose outlines meet in the first master keep meeting (an overlap disappears: illegal).

On masters with no overlap and no collapsed contour the two readings agree (tests check this on
every packaged family). Outlines are compared as rings (touching counts as meeting), with
shapely; ``check_batch`` tests many blends at once (shapely's array functions).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from ..checks import ArgumentError
from ..examples.oracles import CurveRule, all_pairs
from ..geometry.drawing import Drawing

#: |signed area| (font units squared) at or below which a contour counts as collapsed
MIN_AREA = 1e-6


def _signed_areas(curves: np.ndarray) -> np.ndarray:
    x, y = curves[..., 0], curves[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)


def _rings(pts: np.ndarray, offsets: np.ndarray, c: int) -> np.ndarray:
    """Contour ``c`` of every blend in ``pts`` (k, N, 2) as k shapely rings."""
    curve = pts[:, offsets[c] : offsets[c + 1]]
    k, n = curve.shape[:2]
    return shapely.linearrings(curve.reshape(-1, 2), indices=np.repeat(np.arange(k), n))


@dataclass(frozen=True)
class GlyphRule:
    """A glyph's legality rule, decided on its first master (see the module docstring)."""

    curves: CurveRule
    area_checked: tuple[int, ...]
    together: tuple[tuple[int, int], ...]
    designed: bool
    min_area: float
    self_overlapping: tuple[int, ...]
    collapsed: tuple[int, ...]

    @property
    def counts(self) -> tuple[int, ...]:
        """Points per contour of the drawings this rule is for."""
        return self.curves.counts

    def check_batch(self, points) -> np.ndarray:
        """(k,) bool legality of k blends given as a (k, N, 2) array of points (font units, y up)."""
        legal = self.curves.check_batch(points)
        pts = np.asarray(points, dtype=np.float64).reshape(len(legal), -1, 2)
        off = self.curves.offsets
        for c in self.area_checked:
            legal &= np.abs(_signed_areas(pts[:, off[c] : off[c + 1]])) > self.min_area
        for i, j in self.together:
            todo = np.flatnonzero(legal)
            if len(todo):
                meet = shapely.intersects(_rings(pts[todo], off, i), _rings(pts[todo], off, j))
                legal[todo[~meet]] = False
        return legal

    def check(self, drawing: Drawing) -> bool:
        """True if ``drawing`` (registered with the masters) is legal."""
        if tuple(drawing.counts) != self.counts:
            raise ArgumentError(
                f"drawing has contours of {drawing.counts} points; this rule is for {list(self.counts)}"
            )
        return bool(self.check_batch(drawing.points[None])[0])


def glyph_rule(masters: Sequence[Drawing], designed: bool = True, min_area: float = MIN_AREA) -> GlyphRule:
    """The rule for blends of ``masters`` (closed contours, font units, y up), read from the first."""
    if not masters:
        raise ArgumentError("masters must be a non-empty list of drawings")
    first = masters[0]
    if not all(first.closed):
        raise ArgumentError("glyph rules are for closed contours; masters[0] has open curves")
    rings = [shapely.LinearRing(c) for c in first.curves]
    n = len(rings)
    simple = tuple(c for c in range(n) if rings[c].is_simple)
    areas = np.abs([_signed_areas(c) for c in first.curves])
    open_area = tuple(c for c in range(n) if areas[c] > min_area)
    # A contour collapsed in the first master has no shape there to be apart from or to overlap
    # with: under the designed reading its pairs are not ruled.
    pairs = [(i, j) for i, j in all_pairs(range(n)) if not designed or (i in open_area and j in open_area)]
    meet = {(i, j) for i, j in pairs if rings[i].intersects(rings[j])}
    apart = tuple(p for p in pairs if p not in meet)
    curves = CurveRule(
        tuple(first.counts),
        tuple(first.closed),
        simple=simple if designed else tuple(range(n)),
        apart=apart,
        mode="boundary",
    )
    return GlyphRule(
        curves,
        area_checked=open_area if designed else tuple(range(n)),
        together=tuple(sorted(meet)) if designed else (),
        designed=designed,
        min_area=float(min_area),
        self_overlapping=tuple(c for c in range(n) if c not in simple),
        collapsed=tuple(c for c in range(n) if c not in open_area),
    )
