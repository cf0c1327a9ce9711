"""Guessing each curve's direction and start from another drawing (the "match first" button).

Curves are compared in their own bounding boxes, so a curve that moved or grew between the
drawings still compares with itself: a closed curve by the sign of its area (its direction
of travel) and by the point nearest to the reference's start, an open one by its ends.
"""

from __future__ import annotations

import numpy as np

from .report import Issue, quoted
from .sources import Source

# A closed curve's start "is elsewhere" when it is farther than this from the point matching the
# first drawing's start, in units of the curve's own size (a report note, not an error).
START_GAP = 0.15


def normalized(points: np.ndarray) -> np.ndarray:
    """A curve moved and scaled so that its bounding box is centred at 0 with the larger side 1."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    return (points - (lo + hi) / 2) / (float(max(hi - lo)) or 1.0)


def orientation(ref: Source, src: Source) -> list[tuple[bool, int | None, float]]:
    """Per shared position: (runs the other way than in ref?, file point of src nearest to ref's start
    or None, how far the current start is from that point)."""
    out = []
    for rc, c in zip(ref.order, src.order):
        closed = src.drawing.closed[c]
        a = normalized(ref.arranged_curve(rc))
        b = normalized(src.arranged_curve(c))
        if closed != ref.drawing.closed[rc]:
            out.append((False, None, 0.0))
        elif closed:
            # the sign of the shoelace area is the direction of travel round the curve
            area = [float(np.sum(q[:, 0] * np.roll(q[:, 1], -1) - np.roll(q[:, 0], -1) * q[:, 1])) for q in (a, b)]
            here = normalized(src.drawing.curves[c])
            nearest = int(np.argmin(np.linalg.norm(here - a[0], axis=1)))
            gap = float(np.linalg.norm(here[nearest] - here[src.start[c]]))
            out.append((area[0] * area[1] < 0, nearest if gap > 0 else None, gap))
        else:
            same = np.linalg.norm(a[0] - b[0]) + np.linalg.norm(a[-1] - b[-1])
            swapped = np.linalg.norm(a[0] - b[-1]) + np.linalg.norm(a[-1] - b[0])
            out.append((bool(swapped < same), None, 0.0))
    return out


def matched_alike(ref: Source, rc: int, src: Source, c: int, start: bool = False) -> bool:
    """Match automatically made file curves ``rc`` of ref and ``c`` of src one curve and set their
    directions (and, with ``start``, their starts) as they still are: its decision stands."""
    a, b = ref.matched.get(rc), src.matched.get(c)
    if a is None or b is None or a[0] != b[0]:
        return False
    return all(s.flipped[cc] == m[1] and (not start or s.start[cc] == m[2]) for s, cc, m in ((ref, rc, a), (src, c, b)))


def orientation_notes(ref: Source, src: Source, anchored: set[int]) -> list[Issue]:
    """Notes for the curves of src that seem flipped or started elsewhere than in ref (not for anchored
    positions, nor for curves whose direction or start Match automatically set and nobody changed since)."""
    notes = []
    rname = quoted(ref.name)
    for p, (reverse, nearest, gap) in enumerate(orientation(ref, src)):
        rc, c = ref.order[p], src.order[p]
        if reverse and not matched_alike(ref, rc, src, c):
            notes.append(Issue("note", f"Curve {p + 1} seems to run the other way than in {rname}: flip it if so."))
        if nearest is not None and p not in anchored and gap > START_GAP and not matched_alike(ref, rc, src, c, True):
            notes.append(
                Issue(
                    "note",
                    f"Curve {p + 1} starts at another place than in {rname}: set its "
                    "start (or place anchors on it) so the drawings correspond.",
                )
            )
    return notes
