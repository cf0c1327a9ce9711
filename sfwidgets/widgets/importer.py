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
back in the ``seq`` trait once Python has handled it.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import anywidget
import ipywidgets as widgets
import numpy as np
import traitlets

from ..importing import CURVE_COLORS, ImportSession, ImportSessionError, import_state_path
from . import _assets
from ._base import OpensWithFullState, check_kwargs, log
from .serialize import array_to_json
from .snapshot import StaticSnapshot
from .messages import problem_text

# Layout of the import and correspondence views (theme variables only, as in widgets.css).
IMPORT_CSS = """
.sfw-import, .sfw-correspond { display: flex; flex-direction: column; gap: 8px; max-width: 100%; }
.sfw-import-cards, .sfw-correspond-stages, .sfw-correspond-preview { display: flex; flex-wrap: wrap; gap: 10px;
  align-items: flex-start; }
.sfw-import-card { width: 310px; border: 1px solid var(--jp-border-color2, #ddd); border-radius: 4px; padding: 6px;
  box-sizing: border-box; background: var(--jp-layout-color0, #fff); }
.sfw-import-card.sfw-has-error { border-color: var(--jp-error-color1, #d32f2f); }
.sfw-import-head { display: flex; align-items: center; gap: 6px; margin-bottom: 4px; }
.sfw-import-name { font-weight: 600; flex: 1; overflow: hidden; text-overflow: ellipsis; white-space: nowrap; }
.sfw-import-stage { width: 296px; height: 296px; }
.sfw-import-stage, .sfw-correspond-stage { border: 1px solid var(--jp-border-color3, #eee);
  background: var(--jp-layout-color0, #fff); touch-action: none; user-select: none; }
.sfw-import-stage.sfw-picking, .sfw-correspond-stage { cursor: crosshair; }
.sfw-curve-list { list-style: none; margin: 4px 0; padding: 0; }
.sfw-curve-row { display: flex; align-items: center; gap: 4px; padding: 1px 0; }
.sfw-curve-row .sfw-btn { padding: 1px 6px; margin: 0; font-size: var(--jp-ui-font-size0, 11px); }
.sfw-curve-row select { font: inherit; font-size: var(--jp-ui-font-size0, 11px);
  color: var(--jp-ui-font-color1, #222); background: var(--jp-layout-color1, #fff); }
.sfw-curve-info { flex: 1; color: var(--jp-ui-font-color2, #666); font-size: var(--jp-ui-font-size0, 11px); }
.sfw-left-out .sfw-curve-info { font-style: italic; }
.sfw-swatch { display: inline-block; min-width: 1.6em; text-align: center; border-radius: 3px;
  color: #fff; font-weight: 600; font-size: var(--jp-ui-font-size0, 11px); padding: 0 2px; }
.sfw-issues { list-style: none; margin: 4px 0 0 0; padding: 0; font-size: var(--jp-ui-font-size0, 11px); }
.sfw-issue { padding: 2px 4px; margin-top: 2px; border-left: 3px solid var(--jp-border-color1, #bbb); }
.sfw-issue-error { border-left-color: var(--jp-error-color1, #d32f2f); color: var(--jp-error-color1, #d32f2f); }
.sfw-issue-warning { border-left-color: var(--jp-warn-color1, #f57c00); }
.sfw-issue-note { color: var(--jp-ui-font-color2, #666); }
.sfw-curve-label { font-family: var(--jp-ui-font-family, sans-serif); font-weight: 700; paint-order: stroke;
  stroke: var(--jp-layout-color0, #fff); stroke-linejoin: round; }
.sfw-left-curve { stroke: var(--jp-ui-font-color3, #aaa); stroke-dasharray: 4 3; }
.sfw-anchor circle { fill: var(--jp-layout-color0, #fff); stroke-width: 2; vector-effect: non-scaling-stroke;
  cursor: grab; }
.sfw-anchor text { font-family: var(--jp-ui-font-family, sans-serif); font-weight: 700; pointer-events: none;
  fill: var(--jp-ui-font-color1, #222); }
.sfw-anchor.sfw-selected circle { stroke: var(--jp-brand-color1, #1976d2); stroke-width: 3.5; }
.sfw-anchor.sfw-pending circle { stroke-dasharray: 3 2; }
.sfw-anchor-list { list-style: none; margin: 0; padding: 0; display: flex; flex-wrap: wrap; gap: 4px 10px; }
.sfw-anchor-item { display: flex; align-items: center; gap: 4px; }
.sfw-anchor-item[aria-selected="true"] .sfw-swatch { outline: 2px solid var(--jp-brand-color1, #1976d2); }
.sfw-anchor-item.sfw-unused { opacity: 0.55; }
.sfw-anchor-item .sfw-btn { padding: 0 6px; margin: 0; }
.sfw-preview-card { width: 150px; height: 150px; }
.sfw-preview-blend { width: 220px; height: 220px; }
.sfw-preview-dot { stroke: var(--jp-layout-color0, #fff); stroke-width: 1; vector-effect: non-scaling-stroke; }
.sfw-correspond-controls { display: flex; flex-wrap: wrap; gap: 6px 12px; align-items: center; }
.sfw-correspond-controls input[type="number"] { width: 5em; font: inherit; color: var(--jp-ui-font-color1, #222);
  background: var(--jp-layout-color1, #fff); }
.sfw-correspond-controls select { font: inherit; color: var(--jp-ui-font-color1, #222);
  background: var(--jp-layout-color1, #fff); }
.sfw-caption { text-align: center; color: var(--jp-ui-font-color2, #666); font-size: var(--jp-ui-font-size0, 11px); }
"""


def issue_json(issue) -> dict:
    return {"level": issue.level, "text": issue.text}


def session_of(value, cls_name: str) -> ImportSession:
    """The ImportSession behind an ImportPanel, a CorrespondenceEditor or a session itself."""
    if isinstance(value, ImportSession):
        return value
    session = getattr(value, "session", None)
    if isinstance(session, ImportSession):
        return session
    raise TypeError(f"{cls_name}: expected an ImportSession (or a widget holding one), got {type(value).__name__}")


class FamilyMaker(StaticSnapshot):
    """What both import widgets share: one call / one button to a Family, the saved state, and
    a stable text for their notebook output. Put it first among a widget's bases.

    The family made last is ``.family`` (a trait, so it can be observed).
    """

    session: ImportSession

    def _summary(self) -> str:
        made = "no family made yet" if getattr(self, "family", None) is None else "family made"
        return f"{len(self.session)} drawings, {made}"

    def to_family(self, **kwargs):
        """A new Family of the registered drawings (kwargs go to ``Family``); also kept as ``.family``."""
        fam = self.session.to_family(**kwargs)
        self.family = fam
        return fam

    def save_import_state(self, path) -> Path:
        """Write this import (files as SVG text, curve order, flips, starts, anchors, points per curve)
        to ``<path>.import.json`` beside the family file ``path``; returns the sidecar's path."""
        return self.session.save(path)

    def save(self, path) -> Path:
        """Save the family made last to ``path`` and the import state beside it; returns ``path``."""
        if self.family is None:
            raise ImportSessionError("no family to save yet: press Make family or call to_family() first")
        path = self.family.save(path)
        self.save_import_state(path)
        return path

    @staticmethod
    def _load_parts(path, oracle=None):
        """(session, family or None) from a family file and its sidecar (or the sidecar alone)."""
        from ..family import Family

        sidecar = import_state_path(path)
        session = ImportSession.load(sidecar)
        family_path = sidecar.with_name(sidecar.name[: -len(".import.json")])
        family = None
        if family_path.is_file():
            family = Family.load(family_path, oracle=oracle)
            p = session.preview()
            same = p.drawings is not None and len(p.drawings) == family.n_d and all(
                d.counts == e.counts and np.array_equal(d.points, e.points)
                for d, e in zip(p.drawings, family.drawings))
            if not same:
                warnings.warn(f"{sidecar}: this import state does not give the drawings of {family_path} (the family "
                              "was made from another import, or the import was changed after it was made)",
                              stacklevel=3)
        return session, family


class _ImportView(OpensWithFullState, anywidget.AnyWidget):
    """The drawings of an ImportSession as cards (the browser part of ImportPanel)."""

    _esm = _assets.esm("importer.js")
    _css = _assets.css() + IMPORT_CSS

    palette = traitlets.List().tag(sync=True)
    cards = traitlets.List().tag(sync=True)
    summary = traitlets.Dict().tag(sync=True)
    status = traitlets.Unicode("").tag(sync=True)
    seq = traitlets.Int(0).tag(sync=True)

    def __init__(self, panel, **kwargs):
        super().__init__(**kwargs)
        self._panel = panel
        self.palette = list(CURVE_COLORS)
        self.on_msg(self._on_msg)
        self.refresh()
        self._open_comm()

    def refresh(self) -> None:
        session = self._panel.session
        report = session.report()
        cards = []
        for k, name in enumerate(session.names):
            cards.append(self._card(session, k, name, report.drawings[k]))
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
            self.summary = {"text": text, "ready": not errors and n >= 2, "n": n,
                            "issues": [issue_json(i) for i in report.general],
                            "family": repr(fam) if fam is not None else ""}

    @staticmethod
    def _card(session: ImportSession, k: int, name: str, issues) -> dict:
        card = {"uid": session.uid(k), "name": name, "issues": [issue_json(i) for i in issues],
                "error": any(i.level == "error" for i in issues), "readable": True}
        source = session.source_drawing(k)
        if source is None:
            card["readable"] = False
            return card
        arranged = session.arranged(k)
        order, flipped, starts = session.order(k), session.flipped(k), session.starts(k)
        left = session.left_out(k)
        card["points"] = array_to_json(arranged.points)
        card["counts"] = arranged.counts
        card["closed"] = arranged.closed
        card["curves"] = [{"file": c, "closed": bool(source.closed[c]), "n": len(source.curves[c]),
                           "flipped": bool(flipped[c]), "start": int(starts[c])} for c in order]
        card["left"] = [{"file": c, "closed": bool(source.closed[c]), "n": len(source.curves[c])} for c in left]
        if left:
            card["left_points"] = array_to_json(np.concatenate([source.curves[c] for c in left]))
            card["left_counts"] = [len(source.curves[c]) for c in left]
            card["left_closed"] = [bool(source.closed[c]) for c in left]
        return card

    # ------------------------------------------------------------------ browser -> kernel
    def _on_msg(self, _widget, content, buffers) -> None:
        seq = content.get("seq") if isinstance(content, dict) else None
        try:
            self._dispatch(content)
        except Exception as e:  # noqa: BLE001 - a message must never break the kernel's comm
            log.warning("ImportPanel: message %r failed: %s", content, e)
            self.status = problem_text(e, content.get("type") if isinstance(content, dict) else None)
        finally:
            if isinstance(seq, int) and not isinstance(seq, bool):
                self.seq = max(self.seq, seq)

    def _dispatch(self, content) -> None:
        if not isinstance(content, dict) or not isinstance(content.get("type"), str):
            log.warning("ImportPanel: ignoring a message of unexpected shape: %r", content)
            return
        kind = content["type"]
        session = self._panel.session
        if kind == "family":
            fam = self._panel.to_family()
            self.status = (f"Made a family of {fam.n_d} drawings, {fam.template.n_points} points each: "
                           f"it is panel.family in Python.")
            return
        if kind == "match":
            session.match_first()
            self.status = "Matched directions and starts to the first drawing (a guess: check it)."
            return
        uid = content.get("uid")
        k = session.index_of(uid) if isinstance(uid, int) and not isinstance(uid, bool) else None
        if k is None:
            log.info("ImportPanel: ignoring %r for drawing id %r, which is not (or no longer) in the session",
                     kind, uid)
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
        else:
            log.warning("ImportPanel: ignoring a message of unknown type %r", kind)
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
    ``<path>.import.json`` beside it, and ``ImportPanel.load(path)`` reopens both.
    """

    family = traitlets.Any(None, allow_none=True, help="the Family made last (button or to_family)")

    def __init__(self, files=(), tolerance: float = 0.1, session: ImportSession | None = None, **kwargs):
        check_kwargs("ImportPanel", kwargs, ("files", "tolerance", "session"))
        if session is not None and files:
            raise TypeError("ImportPanel: pass files or a session, not both")
        if session is not None and not isinstance(session, ImportSession):
            raise TypeError(f"ImportPanel: session must be an ImportSession, got {type(session).__name__}")
        self.session = session if session is not None else ImportSession(files, tolerance=tolerance)
        self.upload = widgets.FileUpload(accept=".svg,image/svg+xml", multiple=True, description="Upload SVG files",
                                         layout=widgets.Layout(width="auto"))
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
    def load(cls, path, oracle=None) -> "ImportPanel":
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
