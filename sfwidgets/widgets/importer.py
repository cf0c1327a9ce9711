"""ImportPanel: upload SVG files, match their curves, and make a Family of them.

The panel is a FileUpload button above a view (``js/importer.js``) of an
:class:`~sfwidgets.importing.ImportSession`. Each drawing is shown side by side with its
curves numbered and coloured by position, the same colours in every drawing, a dot at each
curve's start and an arrowhead showing its direction. Per curve the view offers its
position, Flip, Start (closed curves: then click where it should start) and Leave out; the
session's report is shown in plain words next to the drawing it concerns. The browser
sends ``{"type": ..., "uid": drawing id, "curve": file curve, "seq": n}`` messages; ids and
file curves do not change when other drawings or curves move, so a late message still
means what the author clicked (or names a removed drawing and is dropped). ``seq`` comes
back in the ``seq`` trait once Python has handled it. After Match automatically the view lists
the proposals for unequal curve counts with an Apply button each (``{"type": "apply_proposal",
"index": i}``, or ``"all": true``); a card with curve edits has Undo last edit (``"undo_edit"``), which
names the other drawings whose edits it takes back too (the same Apply all: ``undo_with``).
"""

from __future__ import annotations

import anywidget
import ipywidgets as widgets
import numpy as np
import traitlets

from ..importing import CURVE_COLORS, ImportSession
from ..importing.automatic import match_automatically, matching_inputs, unsure_file_curves
from ..importing.curve_edits import edit_text, undo_text
from ..importing.proposals import apply_found_proposals, find_again, is_current, match_again, touched_by
from . import _assets
from ._base import HandlesMessages, OpensWithFullState, check_kwargs, log
from ._family_maker import FamilyMaker, issue_json
from .serialize import array_to_json


class _ImportView(OpensWithFullState, HandlesMessages, anywidget.AnyWidget):
    """The drawings of an ImportSession as cards (the browser part of ImportPanel)."""

    _esm = _assets.esm("importer.js")
    _css = _assets.css() + _assets.css("import.css")
    _message_types = (
        "family",
        "match",
        "auto_match",
        "apply_proposal",
        "undo_edit",
        "remove",
        "place",
        "flip",
        "start",
        "leave_out",
        "use",
    )
    _echoes_seq = True
    _message_owner = "ImportPanel"

    palette = traitlets.List().tag(sync=True)
    cards = traitlets.List().tag(sync=True)
    summary = traitlets.Dict().tag(sync=True)
    status = traitlets.Unicode("").tag(sync=True)
    seq = traitlets.Int(0).tag(sync=True)

    def __init__(self, panel, **kwargs):
        super().__init__(**kwargs)
        self._panel = panel
        self.palette = list(CURVE_COLORS)
        self._listen()
        self.refresh()
        self._open_comm()

    def refresh(self) -> None:
        session = self._panel.session
        report = session.report()
        cards = []
        for k, name in enumerate(session.names):
            card = self._card(session, k, name, report.drawings[k])
            card["unsure"] = sorted(self._panel.unsure.get(session.uid(k), ()))
            cards.append(card)
        n = len(session)
        errors = report.errors
        if errors:
            text = f"{len(errors)} problem{'s' if len(errors) != 1 else ''} to fix before making a family."
        elif n < 2:
            text = "Add at least two drawings."
        else:
            text = f"{n} drawings with {len(session.order(0))} matching curves: ready to make a family."
        fam = self._panel.family
        with self.hold_sync():
            self.cards = cards
            self.summary = {
                "text": text,
                "ready": not errors and n >= 2,
                "n": n,
                "issues": [issue_json(i) for i in report.general],
                "family": repr(fam) if fam is not None else "",
                "proposals": [
                    {"index": i, "action": p.action, "text": p.text} for i, p in enumerate(self._panel.proposals)
                ],
            }

    @staticmethod
    def _card(session: ImportSession, k: int, name: str, issues) -> dict:
        card = {
            "uid": session.uid(k),
            "name": name,
            "issues": [issue_json(i) for i in issues],
            "error": any(i.level == "error" for i in issues),
            "readable": True,
        }
        source = session.source_drawing(k)
        if source is not None:
            card["edits"] = [edit_text(r) for r in session.curve_edits(k)]
            card["undo_with"] = [session.names[j] for j in session.undone_with(k)] if card["edits"] else []
        if source is None:
            card["readable"] = False
            return card
        arranged = session.arranged(k)
        order, flipped, starts = session.order(k), session.flipped(k), session.starts(k)
        left = session.left_out(k)
        card["points"] = array_to_json(arranged.points)
        card["counts"] = arranged.counts
        card["closed"] = arranged.closed
        card["curves"] = [
            {
                "file": c,
                "closed": bool(source.closed[c]),
                "n": len(source.curves[c]),
                "flipped": bool(flipped[c]),
                "start": int(starts[c]),
            }
            for c in order
        ]
        card["left"] = [{"file": c, "closed": bool(source.closed[c]), "n": len(source.curves[c])} for c in left]
        if left:
            card["left_points"] = array_to_json(np.concatenate([source.curves[c] for c in left]))
            card["left_counts"] = [len(source.curves[c]) for c in left]
            card["left_closed"] = [bool(source.closed[c]) for c in left]
        return card

    # ------------------------------------------------------------------ browser -> kernel
    def _dispatch(self, kind: str, content: dict) -> None:
        session = self._panel.session
        if kind == "family":
            fam = self._panel.to_family()
            self.status = (
                f"Made a family of {fam.n_d} drawings, {fam.template.n_points} points each: "
                f"it is panel.family in Python."
            )
            return
        if kind == "auto_match":
            c = self._panel.match_automatically()
            self.status = c.report
            return
        if kind == "apply_proposal":
            if content.get("all") is True:
                done = list(self._panel.proposals)
                c = self._panel.apply_proposals()
            else:
                done = [self._panel._proposal(content.get("index"))]
                c = self._panel.apply_proposal(content.get("index"))
            applied = "; ".join(p.text for p in done)
            self.status = f"Applied: {applied}. Matched again: {c.report}"
            return
        if kind == "match":
            session.match_first()
            self.status = "Matched directions and starts to the first drawing (a guess: check it)."
            return
        uid = content.get("uid")
        k = session.index_of(uid) if isinstance(uid, int) and not isinstance(uid, bool) else None
        if k is None:
            log.info(
                "ImportPanel: ignoring %r for drawing id %r, which is not (or no longer) in the session", kind, uid
            )
            self.status = "That drawing was removed; nothing changed."
            return
        curve = content.get("curve")
        if kind == "remove":
            session.remove(k)
        elif kind == "place":
            session.place(k, curve, content.get("position"))
        elif kind == "flip":
            session.flip(k, curve)
        elif kind == "start":
            session.set_start(k, curve, content.get("point"))
        elif kind == "leave_out":
            session.leave_out(k, curve)
        elif kind == "use":
            session.use(k, curve)
        elif kind == "undo_edit":
            self.status = undo_text(session.names, k, self._panel.undo_edit(k))
            return
        self.status = ""


class ImportPanel(FamilyMaker, widgets.VBox):
    """Upload several SVG files (or pass their paths), match their curves, make a Family.

    Parameters
    ----------
    files : SVG file paths (or SVG text) to start with; more can be uploaded.
    tolerance : flattening tolerance for curves, in the files' user units.
    session : an existing :class:`~sfwidgets.importing.ImportSession` to show instead.

    ``panel.session`` is the state (see its ``report()``), ``panel.to_family(**kwargs)`` or the
    Make family button gives a new Family (also ``panel.family``), ``panel.correspondence()``
    opens a CorrespondenceEditor on the same session, ``panel.save(path)`` saves the family and
    ``<path>.import.json`` beside it, and ``ImportPanel.load(path)`` reopens both. After
    ``panel.match_automatically()`` (the Match automatically button), ``panel.proposals`` lists the
    merge / split / drop proposals for unequal curve counts, ``panel.apply_proposal(i)`` (an Apply
    button) carries one out as an edit of the session's file curves and matches again, and
    ``panel.undo_edit(drawing)`` (the card's Undo last edit) takes a drawing's last edit back.
    """

    family = traitlets.Any(None, allow_none=True, help="the Family made last (button or to_family)")
    correspondence_found = traitlets.Any(None, allow_none=True, help="the last match_automatically result")

    def __init__(self, files=(), tolerance: float = 0.1, session: ImportSession | None = None, **kwargs):
        check_kwargs("ImportPanel", kwargs, ("files", "tolerance", "session"))
        if session is not None and files:
            raise TypeError("ImportPanel: pass files or a session, not both")
        if session is not None and not isinstance(session, ImportSession):
            raise TypeError(f"ImportPanel: session must be an ImportSession, got {type(session).__name__}")
        self.session = session if session is not None else ImportSession(files, tolerance=tolerance)
        self.unsure: dict[int, set[int]] = {}  # drawing id -> file curves Match automatically was unsure about
        self.upload = widgets.FileUpload(
            accept=".svg,image/svg+xml",
            multiple=True,
            description="Upload SVG files",
            layout=widgets.Layout(width="auto"),
        )
        self.view = _ImportView(self)
        super().__init__(children=[self.upload, self.view], **kwargs)
        self.upload.observe(self._on_upload, names="value")
        self.session.observe(self._on_session, names="version")

    def _on_session(self, change) -> None:
        try:
            self.view.refresh()
        except Exception as e:  # noqa: BLE001 - never break the session's other observers
            log.warning("ImportPanel: refresh failed: %s", e)

    @traitlets.observe("family")
    def _on_family(self, change) -> None:
        if getattr(self, "view", None) is not None:
            self.view.refresh()

    def _on_upload(self, change) -> None:
        files = change["new"] or ()
        if not files:
            return
        added = []
        with self.session.batch():
            for f in files:
                name = str(f.get("name") or "upload.svg")
                content = f.get("content")
                data = content.tobytes() if isinstance(content, memoryview) else bytes(content or b"")
                self.session.add_file(data, name=name)
                added.append(name)
        self.view.status = f"Added {', '.join(added)}."
        self.upload.value = ()  # ready for the next upload; the files now live in the session

    def add_files(self, *files) -> None:
        """Add SVG files (paths or SVG text), as an upload does."""
        with self.session.batch():
            for f in files:
                self.session.add_file(f)

    def match_automatically(self, **options):
        """Arrange the curves and place anchors by :func:`sfwidgets.correspond` (the "Match automatically" button).

        Returns the :class:`~sfwidgets.Correspondence` (also ``panel.correspondence_found``); curves it
        is unsure about are marked in the view until the next automatic match. Every manual tool
        works on top of the result. Its merge / split / drop proposals are listed in the view
        (``panel.proposals``), each with an Apply button (``apply_proposal(i)``).
        """
        c = match_automatically(self.session, **options)
        self._found(c)
        return c

    @property
    def proposals(self) -> list:
        """The last automatic match's merge / split / drop proposals, while they still fit the session's curves."""
        c = self.correspondence_found
        return list(c.proposals) if c is not None and is_current(self.session, c) else []

    def _proposal(self, index):
        found = self.proposals
        if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < len(found):
            if not found:
                raise IndexError("there is no proposal to apply (press Match automatically first)")
            raise IndexError(f"proposal {index!r} is out of range (there are {len(found)}: 0..{len(found) - 1})")
        return found[index]

    def apply_proposal(self, index: int):
        """Carry out proposal ``index`` of ``panel.proposals`` (as the Apply button does) and match again.

        The merge, split or drop becomes a curve edit of that drawing (saved with the session,
        undone by :meth:`undo_edit`); matching again keeps every position whose curves it did not
        change. Returns the new :class:`~sfwidgets.Correspondence` (also ``correspondence_found``).
        """
        return self.apply_proposals(self._proposal(index))

    def apply_proposals(self, *proposals):
        """Carry out several proposals at once (default: all of ``panel.proposals``) and match again."""
        c = self.correspondence_found
        if c is None:
            raise ValueError("there is no proposal to apply (press Match automatically first)")
        found = apply_found_proposals(self.session, c, proposals or self.proposals)
        self._found(found)
        return found

    def undo_edit(self, drawing: int) -> dict:
        """Undo the last curve edit of ``drawing`` (the Undo button of its card); returns the edit's record
        (``ImportSession.undo_edit``: with ``restored``, ``undone`` and ``anchors_removed``).

        An edit Apply made is undone with the others of the same Apply (Apply all: in every drawing)
        and the matching after it: the arrangement and anchors come back as they were before Apply,
        and the proposals are listed again. When that is not possible any more (another drawing was
        edited since), only this edit is undone and, after an automatic match, the curves it gives
        back are matched again.
        """
        record = self.session.undo_edit(drawing)
        c = self.correspondence_found
        readable = all(self.session.source_drawing(k) is not None for k in range(len(self.session)))
        if c is not None and readable:
            if record["restored"]:
                self._found(find_again(self.session, **c.options))
            else:
                touched = [set() for _ in range(len(self.session))]
                touched[drawing] = touched_by(record)
                self._found(match_again(self.session, touched, **c.options))
        return record

    def _found(self, c) -> None:
        marks = unsure_file_curves(c, matching_inputs(self.session)[1])
        self.unsure = {self.session.uid(k): marks[k] for k in range(len(marks))}
        self.correspondence_found = c
        self.view.refresh()

    def report(self):
        """The session's report: what does not match, per drawing, in plain words."""
        return self.session.report()

    def registered(self):
        """The session's registered drawings (`ImportSession.registered`)."""
        return self.session.registered()

    def correspondence(self, **kwargs):
        """A CorrespondenceEditor on this panel's session (changes show in both)."""
        from .correspondence import CorrespondenceEditor

        return CorrespondenceEditor(self.session, **kwargs)

    @classmethod
    def load(cls, path, oracle=None) -> ImportPanel:
        """Reopen an import saved with ``save`` / ``save_import_state``: ``path`` is the family file
        (its ``.import.json`` is read, and the family itself when the file exists) or the sidecar."""
        session, family = cls._load_parts(path, oracle=oracle)
        panel = cls(session=session)
        panel.family = family
        return panel

    def close(self) -> None:
        """Close the panel and its parts, and stop following the import session."""
        session = getattr(self, "session", None)
        if session is not None:
            try:
                session.unobserve(self._on_session, names="version")
            except ValueError:
                pass
        for part in (getattr(self, "view", None), getattr(self, "upload", None)):
            if part is not None:
                part.close()
        super().close()
