"""Bringing your own drawings: SVG files -> matching curves -> registered drawings -> a Family.

An :class:`ImportSession` holds everything an author decides while importing (no widget
library here; ``ImportPanel`` and ``CorrespondenceEditor`` are views of a session):

* the **sources**: SVG files (kept as text, so a saved session reopens without the files)
  or drawings given directly;
* per drawing the **curve order** (which of the file's curves is curve 1, 2, ...; curves not
  listed are *left out*), which curves are **flipped** (travelled the other way) and each
  closed curve's **start** point;
* the **anchors**: sparse point correspondences, one point per drawing on the same curve;
* ``points_per_curve`` for the registration.

Curves are named two ways. A *file curve* is a curve's index in its file (document order,
from 0); it never changes, so flips, starts and anchors are stored against it. A
*position* is a curve's place in the arranged order (from 0 in the API; the panel and every
report number positions from 1, "curve 1"). Anchors are given and shown in arranged
coordinates, like :func:`sfwidgets.register`'s ``anchors``: ``(position, [entry per
drawing])`` with an int entry a point index and a float in [0, 1) a fraction of the arc
length. They are stored against the file curves, so flipping or restarting a curve keeps
them on the same points; reordering curves so that an anchor's points no longer sit on one
position is reported and that anchor is not used.

:meth:`ImportSession.report` says in plain words what does not match (curve counts, closed
against open curves, unusable files or elements, anchors that no longer line up), next to
the drawing it concerns. :meth:`ImportSession.registered` gives the registered drawings,
:meth:`ImportSession.to_family` a new Family, and :meth:`ImportSession.save` /
:meth:`ImportSession.load` keep the session in a sidecar ``<family file>.import.json``.

A drawing's file curves can be edited (:meth:`ImportSession.merge_curves`, ``split_curve``,
``drop_curve``, undone last first by ``undo_edit``): the edits are saved with the session and
replayed on the files when it is loaded. Each edit (an Apply: all its edits and the matching after
them) is one undo step, which gives the arrangement and anchors back exactly as they were
before. Match automatically (`automatic`) arranges the curves by :func:`sfwidgets.correspond`,
and its merge / split / drop proposals become such edits (`proposals`).

The package, one job per module: `report` (issues, report, preview and their words),
`sources` (one drawing and its arrangement), `anchors`, `orientation` (direction and start
guesses), `findings` (the checks behind the report), `state` (the saved file), `anchor_edits`
and `curve_edits` (the session's anchor and curve-edit methods), `undo_steps` (what an undo of
an edit gives back), `automatic` and `proposals`
(Match automatically and its proposals) and `session` (:class:`ImportSession`, which joins them).
"""

from .orientation import START_GAP  # noqa: F401 - importable from sfwidgets.importing, as before
from .report import ImportSessionError, Issue, Preview, Report
from .session import ImportSession
from .sources import CURVE_COLORS, colour_by_position
from .state import FORMAT, MAX_STATE_BYTES, VERSION, import_state_path  # noqa: F401

__all__ = [
    "ImportSession",
    "ImportSessionError",
    "Issue",
    "Report",
    "Preview",
    "CURVE_COLORS",
    "colour_by_position",
    "import_state_path",
    "FORMAT",
    "VERSION",
]

# Documented, referenced and shown under the path they are imported from.
for _name in __all__:
    _obj = globals()[_name]
    if hasattr(_obj, "__module__") and callable(_obj):
        _obj.__module__ = __name__
del _name, _obj
