"""What the import widgets share (ImportPanel and CorrespondenceEditor): the session behind a
widget, issues as JSON, and one call / one button to a Family with its saved import state.

Its own module so that ``importer`` and ``correspondence`` both import it and not each other.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..importing import ImportSession, ImportSessionError, import_state_path
from .snapshot import StaticSnapshot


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
            same = (
                p.drawings is not None
                and len(p.drawings) == family.n_d
                and all(
                    d.counts == e.counts and np.array_equal(d.points, e.points)
                    for d, e in zip(p.drawings, family.drawings)
                )
            )
            if not same:
                warnings.warn(
                    f"{sidecar}: this import state does not give the drawings of {family_path} (the family "
                    "was made from another import, or the import was changed after it was made)",
                    stacklevel=3,
                )
        return session, family
