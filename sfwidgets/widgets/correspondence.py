"""CorrespondenceEditor: place sparse point correspondences (anchors) and watch the registration.

Click a point on a curve in one drawing, then the corresponding point in each of the others:
that makes an anchor, shown as a numbered marker in every drawing. Markers can be dragged
along their curve and deleted. Below, the registered drawings and a 50 % blend of two of them
update after every change, so a bad correspondence shows at once; ``points_per_curve`` is
adjustable. A click near a vertex (within a few pixels) takes that vertex, so the anchor is
exactly that point; elsewhere it is the point of the curve under the pointer (an arc-length
fraction). The browser sends ``add`` / ``move`` / ``delete`` / ``points_per_curve`` /
``family`` messages with a ``seq`` that Python echoes; ``add`` and ``move`` also carry the
session's ``arrangement`` number they were made against, and Python drops them (saying so)
when the curves were reordered, flipped or restarted in the meantime.
"""

from __future__ import annotations

import numbers

import anywidget
import traitlets

from ..geometry.drawing import Drawing
from ..importing import CURVE_COLORS, ImportSession, ImportSessionError
from ..importing.automatic import match_automatically
from . import _assets
from ._base import HandlesMessages, OpensWithFullState, check_kwargs, log
from ._family_maker import FamilyMaker, issue_json, session_of
from .serialize import array_to_json


class CorrespondenceEditor(OpensWithFullState, FamilyMaker, HandlesMessages, anywidget.AnyWidget):
    """Anchors between drawings, a live registered preview and a 50 % blend.

    Parameters
    ----------
    drawings : a list of Drawings (all with the same number of curves, open/closed alike), or
        an ImportSession / ImportPanel to share (its curve order, flips and starts apply).
    points_per_curve : None (automatic), an int for every curve, or one int per curve.
    names : names of the drawings (when a list of Drawings is given).
    size : width and height of each drawing's stage, in pixels.
    automatic : start from :func:`sfwidgets.correspond`'s proposal: curves ordered, flipped and
        started, and its anchors placed (``editor.correspondence_found`` is the correspondence).
    """

    _esm = _assets.esm("correspondence.js")
    _css = _assets.css() + _assets.css("import.css")
    _message_types = ("add", "move", "delete", "points_per_curve", "family")
    _echoes_seq = True

    palette = traitlets.List().tag(sync=True)
    drawings = traitlets.List().tag(sync=True)
    arrangement = traitlets.Int(0).tag(sync=True)
    anchors = traitlets.List().tag(sync=True)
    preview = traitlets.Dict().tag(sync=True)
    points_per_curve = traitlets.Any(None, allow_none=True).tag(sync=True)
    issues = traitlets.List().tag(sync=True)
    size = traitlets.Int(286).tag(sync=True)
    status = traitlets.Unicode("").tag(sync=True)
    seq = traitlets.Int(0).tag(sync=True)
    family = traitlets.Any(None, allow_none=True, help="the Family made last (button or to_family)")

    def __init__(self, drawings, points_per_curve=None, names=None, size: int = 286, automatic: bool = False, **kwargs):
        check_kwargs("CorrespondenceEditor", kwargs, ("drawings", "points_per_curve", "names", "size", "automatic"))
        if not isinstance(size, numbers.Integral) or isinstance(size, bool) or size < 120:
            raise ValueError(f"size must be an integer number of pixels >= 120, got {size!r}")
        if isinstance(drawings, (list, tuple)):
            for i, d in enumerate(drawings):
                if not isinstance(d, Drawing):
                    raise TypeError(f"CorrespondenceEditor: drawing {i} is a {type(d).__name__}, not a Drawing")
            session = ImportSession(drawings=drawings, names=names, points_per_curve=points_per_curve)
        else:
            if names is not None:
                raise TypeError("CorrespondenceEditor: names are only for a list of Drawings")
            session = session_of(drawings, "CorrespondenceEditor")
            if points_per_curve is not None:
                session.points_per_curve = points_per_curve
        if not isinstance(automatic, bool):
            raise TypeError(f"CorrespondenceEditor: automatic must be True or False, got {automatic!r}")
        # start from sf.correspond's proposal (order, flips, starts and anchors) when asked
        found = match_automatically(session) if automatic else None
        super().__init__(**kwargs)
        self.correspondence_found = found
        self.session = session
        self.size = int(size)
        self.palette = list(CURVE_COLORS)
        self._sent_arrangement = None
        self._listen()
        self.session.observe(self._on_session, names="version")
        self.refresh()
        self._open_comm()

    # ------------------------------------------------------------------ kernel -> browser
    def _on_session(self, change) -> None:
        try:
            self.refresh()
        except Exception as e:  # noqa: BLE001 - never break the session's other observers
            log.warning("CorrespondenceEditor: refresh failed: %s", e)

    def refresh(self) -> None:
        """Send the drawings (when their arrangement changed), the anchors and the registered preview."""
        s = self.session
        with self.hold_sync():
            if self._sent_arrangement != s.arrangement:
                self.drawings = [self._drawing(k) for k in range(len(s))]
                self.arrangement = s.arrangement
                self._sent_arrangement = s.arrangement
            self.anchors = self._anchors()
            self.preview = self._preview()
            self.points_per_curve = s.points_per_curve
            rep = s.report()
            self.issues = [issue_json(i) for i in rep.general] + [
                {"level": i.level, "text": f"\u201c{n}\u201d: {i.text}"}
                for n, issues in zip(rep.names, rep.drawings)
                for i in issues
                if i.level == "error"
            ]

    def _drawing(self, k: int) -> dict:
        s = self.session
        out = {"uid": s.uid(k), "name": s.names[k], "readable": s.source_drawing(k) is not None}
        if out["readable"]:
            d = s.arranged(k)
            out.update(points=array_to_json(d.points), counts=d.counts, closed=d.closed)
        return out

    def _anchors(self) -> list[dict]:
        s = self.session
        pairs, used = s.register_anchors()
        out = []
        for a in s.anchors:
            xy = []
            for k, (pos, entry) in enumerate(zip(a["positions"], a["points"])):
                xy.append(None if pos is None or entry is None else [float(v) for v in s.point_of(k, pos, entry)])
            out.append(
                {
                    "id": a["id"],
                    "label": a["label"],
                    "curve": a["curve"],
                    "positions": a["positions"],
                    "points": [
                        None if e is None else (int(e) if isinstance(e, numbers.Integral) else float(e))
                        for e in a["points"]
                    ],
                    "xy": xy,
                    "used": a["id"] in used,
                }
            )
        return out

    def _preview(self) -> dict:
        p = self.session.preview()
        if p.drawings is None:
            return {"error": p.error or "no drawings"}
        return {
            "error": None,
            "points": [array_to_json(d.points) for d in p.drawings],
            "counts": p.drawings[0].counts,
            "closed": p.drawings[0].closed,
            "anchors": [[int(a), int(j)] for a, j in p.anchor_points.items()],
            "n_points": int(p.drawings[0].n_points),
        }

    # ------------------------------------------------------------------ browser -> kernel
    def _stale(self, content) -> bool:
        if content.get("arrangement") != self.session.arrangement:
            log.info(
                "CorrespondenceEditor: ignoring %r made against arrangement %r (now %r)",
                content.get("type"),
                content.get("arrangement"),
                self.session.arrangement,
            )
            self.status = (
                "The drawings changed (curves reordered, flipped or restarted) while you clicked; "
                "nothing changed, please click again."
            )
            return True
        return False

    def _index(self, uid):
        k = self.session.index_of(uid) if isinstance(uid, int) and not isinstance(uid, bool) else None
        if k is None:
            raise ImportSessionError(f"drawing id {uid!r} is not (or no longer) in the session")
        return k

    def _dispatch(self, kind: str, content: dict) -> None:
        s = self.session
        if kind == "add":
            if self._stale(content):
                return
            picks = content.get("picks")
            if not isinstance(picks, list) or len(picks) != len(s):
                raise ImportSessionError(f"an anchor needs one point in each of the {len(s)} drawings")
            points = [None] * len(s)
            curves = set()
            for pick in picks:
                k = self._index(pick.get("uid"))
                points[k] = pick.get("point")
                curves.add(pick.get("curve"))
            if len(curves) != 1 or any(p is None for p in points):
                raise ImportSessionError("an anchor's points must be on the same curve, one in every drawing")
            aid = s.add_anchor(curves.pop(), points)
            self.status = f"Added anchor {s.anchor_label(aid)}."
        elif kind == "move":
            if self._stale(content):
                return
            aid = content.get("id")
            if aid not in [a["id"] for a in s.anchors]:
                log.info("CorrespondenceEditor: ignoring a move of anchor %r, which was deleted", aid)
                return
            s.move_anchor(aid, self._index(content.get("uid")), content.get("point"))
            self.status = ""
        elif kind == "delete":
            aid = content.get("id")
            if aid not in [a["id"] for a in s.anchors]:
                log.info("CorrespondenceEditor: ignoring a delete of anchor %r, which is gone already", aid)
                return
            label = s.anchor_label(aid)
            s.delete_anchor(aid)
            self.status = f"Deleted anchor {label}."
        elif kind == "points_per_curve":
            value = content.get("value")
            s.points_per_curve = None if value in (None, "", 0) else value
            self.status = ""
        elif kind == "family":
            fam = self.to_family()
            self.status = (
                f"Made a family of {fam.n_d} drawings, {fam.template.n_points} points each: "
                f"it is editor.family in Python."
            )

    # ------------------------------------------------------------------ Python API
    def registered(self) -> list[Drawing]:
        """The session's registered drawings, anchors applied (`ImportSession.registered`)."""
        return self.session.registered()

    def report(self):
        """The session's report of what does not match (`ImportSession.report`)."""
        return self.session.report()

    @property
    def anchor_points(self) -> dict[int, int]:
        """Anchor id -> its point index in the registered drawings (only anchors in use)."""
        return dict(self.session.preview().anchor_points)

    @classmethod
    def load(cls, path, oracle=None, **kwargs) -> CorrespondenceEditor:
        """Reopen a saved import (the family file or its ``.import.json``) in an editor."""
        session, family = cls._load_parts(path, oracle=oracle)
        editor = cls(session, **kwargs)
        editor.family = family
        return editor

    def close(self) -> None:
        """Close the widget and stop following the import session."""
        session = getattr(self, "session", None)
        if session is not None:
            try:
                session.unobserve(self._on_session, names="version")
            except ValueError:
                pass
        super().close()


__all__ = ["CorrespondenceEditor"]
