"""Match automatically: let :func:`sfwidgets.correspond` arrange an import session's curves and place anchors.

The session's own tools stay in charge: the proposal is written as an order, flips, starts and
anchors (on the file curves), so every manual tool (Place, Flip, Start, Leave out, dragging an
anchor in the CorrespondenceEditor) works on top of it and the session saves it as usual.
"""

from __future__ import annotations

import numpy as np

from ..geometry.correspondence import Correspondence, correspond
from .report import ImportSessionError, quoted

__all__ = ["match_automatically", "unsure_file_curves"]


def _file_fraction(fraction: float, closed: bool, flipped: bool) -> float:
    """An arc fraction on the (possibly reversed) curve as the fraction along the file curve."""
    if not flipped:
        f = fraction
    else:
        f = (1.0 - fraction) % 1.0 if closed else 1.0 - fraction
    f = float(f) % 1.0 if closed else float(f)
    return 0.0 if f >= 1.0 else f


def match_automatically(session, **options) -> Correspondence:
    """Arrange every drawing of ``session`` by :func:`sfwidgets.correspond` and replace its anchors.

    Curves matched in every drawing are put in the reference's order, flipped to run the same
    way and (closed curves) started at the matched point; the others are left out (the
    correspondence's ``proposals`` say what to do with them). The proposed anchors replace the
    session's anchors. ``options`` go to ``correspond`` (``reference``, ``anchors_per_curve``,
    ...). Returns the correspondence, whose ``report`` says what it is unsure about.
    """
    drawings = []
    for k, name in enumerate(session.names):
        d = session.source_drawing(k)
        if d is None:
            raise ImportSessionError(f"{quoted(name)} could not be read; remove it before matching automatically")
        drawings.append(d)
    c = correspond(drawings, names=session.names, **options)
    with session.batch():
        session.clear_anchors()
        for k, d in enumerate(drawings):
            session.set_order(k, c.curve_map[k])
            for j, b in enumerate(c.curve_map[k]):
                session.flip(k, b, c.reversed[k][j])
                if d.closed[b]:
                    start = c.drawings[k].curves[j][0]
                    session.set_start(k, b, int(np.argmin(np.linalg.norm(d.curves[b] - start, axis=1))))
        for j, entries in c.anchors:
            at = []
            for k, d in enumerate(drawings):
                b = c.curve_map[k][j]
                at.append([b, _file_fraction(entries[k], d.closed[b], c.reversed[k][j])])
            session.restore_anchor(at, where="match_automatically")
    return c


def unsure_file_curves(c: Correspondence) -> list[set[int]]:
    """Per drawing, the file curves of the output curves the correspondence is unsure about."""
    low = c.low_confidence
    return [{int(c.curve_map[k][j]) for j in low} for k in range(len(c.curve_map))]
