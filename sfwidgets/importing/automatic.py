"""Match automatically: let :func:`sfwidgets.correspond` arrange an import session's curves and place anchors.

The session's own tools stay in charge: the proposal is written as an order, flips, starts and
anchors (on the file curves), so every manual tool (Place, Flip, Start, Leave out, dragging an
anchor in the CorrespondenceEditor) works on top of it and the session saves it as usual.
"""

from __future__ import annotations

import numpy as np

from ..geometry.correspondence import Correspondence, correspond
from ..geometry.drawing import Drawing
from .report import ImportSessionError, quoted

__all__ = ["match_automatically", "unsure_file_curves", "matching_inputs", "file_groups", "arrange_groups"]


def _file_fraction(fraction: float, closed: bool, flipped: bool) -> float:
    """An arc fraction on the (possibly reversed) curve as the fraction along the file curve."""
    if not flipped:
        f = fraction
    else:
        f = (1.0 - fraction) % 1.0 if closed else 1.0 - fraction
    f = float(f) % 1.0 if closed else float(f)
    return 0.0 if f >= 1.0 else f


def matching_inputs(session) -> tuple[list[Drawing], list[list[int]]]:
    """What Match automatically matches: every drawing's file curves but the dropped ones, and per
    drawing the file curve of each of those input curves."""
    drawings, files = [], []
    for k, name in enumerate(session.names):
        d = session.source_drawing(k)
        if d is None:
            raise ImportSessionError(f"{quoted(name)} could not be read; remove it before matching automatically")
        gone = set(session.dropped(k))
        keep = [c for c in range(len(d.curves)) if c not in gone]
        if gone:
            d = Drawing(
                [d.curves[c] for c in keep], closed=[d.closed[c] for c in keep], style=[d.style[c] for c in keep]
            )
        drawings.append(d)
        files.append(keep)
    return drawings, files


def file_groups(c: Correspondence, files: list[list[int]]) -> list[list[int]]:
    """Per output curve j of ``c``, the file curve of every drawing that became it."""
    return [[files[k][c.curve_map[k][j]] for k in range(len(files))] for j in range(len(c.counts))]


def arrange_groups(session, c: Correspondence, files: list[list[int]], js) -> None:
    """Flip and start the file curves of output curves ``js`` as ``c`` says, and add ``c``'s anchors on them."""
    groups = file_groups(c, files)
    for j in js:
        for k, b in enumerate(groups[j]):
            d = session.source_drawing(k)
            session.flip(k, b, c.reversed[k][j])
            if d.closed[b]:
                start = c.drawings[k].curves[j][0]
                session.set_start(k, b, int(np.argmin(np.linalg.norm(d.curves[b] - start, axis=1))))
            session.mark_matched(k, b, j)
    wanted = set(js)
    for j, entries in c.anchors:
        if j in wanted:
            at = []
            for k, b in enumerate(groups[j]):
                closed = session.source_drawing(k).closed[b]
                at.append([b, _file_fraction(entries[k], closed, c.reversed[k][j])])
            session.restore_anchor(at, where="match_automatically")


def match_automatically(session, **options) -> Correspondence:
    """Arrange every drawing of ``session`` by :func:`sfwidgets.correspond` and replace its anchors.

    Curves matched in every drawing are put in the reference's order, flipped to run the same
    way and (closed curves) started at the matched point; the others are left out (the
    correspondence's ``proposals`` say what to do with them; ``apply_found_proposals`` carries
    them out). Dropped curves are not matched. The proposed anchors replace the session's
    anchors. ``options`` go to ``correspond`` (``reference``, ``anchors_per_curve``, ...).
    Returns the correspondence, whose ``report`` says what it is unsure about; its curve
    indices are those of `matching_inputs` (the file curves when none is dropped).
    """
    drawings, files = matching_inputs(session)
    c = correspond(drawings, names=session.names, **options)
    groups = file_groups(c, files)
    with session.batch():
        session.clear_anchors()
        for k in range(len(drawings)):
            session.set_order(k, [g[k] for g in groups])
            for b in range(len(session.source_drawing(k).curves)):  # an earlier match's curves
                session.mark_matched(k, b, None)
        arrange_groups(session, c, files, range(len(groups)))
    return c


def unsure_file_curves(c: Correspondence, files: list[list[int]] | None = None) -> list[set[int]]:
    """Per drawing, the file curves of the output curves the correspondence is unsure about
    (``files``: `matching_inputs`' file curves, when some were dropped)."""
    low = c.low_confidence
    groups = [[c.curve_map[k][j] for k in range(len(c.curve_map))] for j in range(len(c.counts))]
    if files is not None:
        groups = file_groups(c, files)
    return [{int(groups[j][k]) for j in low} for k in range(len(c.curve_map))]
