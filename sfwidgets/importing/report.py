"""What an import session finds, in plain words: issues per drawing, the report, the preview.

Also the phrasing helpers every message of the import uses (`quoted`, `plural`), so that the
report, the errors and the panel speak alike, and the words for curve edits and their undo
(`edit_text`, `undo_text`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..geometry.drawing import Drawing


class ImportSessionError(ValueError):
    """The session cannot give registered drawings, or a call or a saved state is wrong."""


def quoted(name: str) -> str:
    """A drawing's name in curly quotes, as every message shows it."""
    return f"\u201c{name}\u201d"


def plural(n: int, word: str) -> str:
    """``"1 curve"``, ``"2 curves"``."""
    return f"{n} {word}" + ("" if n == 1 else "s")


@dataclass(frozen=True)
class Issue:
    """One finding in plain words. level: "error" (blocks registration), "warning", or "note"."""

    level: str
    text: str

    def __str__(self) -> str:
        return f"{self.level}: {self.text}"


@dataclass
class Report:
    """Findings per drawing (``drawings[k]``, in the order of the sources) and about all of them."""

    names: list[str]
    drawings: list[list[Issue]]
    general: list[Issue]

    @property
    def errors(self) -> list[str]:
        """Every error, each prefixed with the drawing it concerns; empty when the drawings can be registered."""
        out = [
            f"{quoted(n)}: {i.text}"
            for n, issues in zip(self.names, self.drawings)
            for i in issues
            if i.level == "error"
        ]
        return out + [i.text for i in self.general if i.level == "error"]

    @property
    def ok(self) -> bool:
        """True when there is no error (warnings may remain)."""
        return not self.errors

    def __str__(self) -> str:
        lines = []
        for name, issues in zip(self.names, self.drawings):
            lines.append(f"{quoted(name)}:" + ("" if issues else " ok"))
            lines.extend(f"  - {i}" for i in issues)
        lines.extend(f"- {i}" for i in self.general)
        if not lines:
            lines.append("no drawings yet")
        return "\n".join(lines)

    def _repr_pretty_(self, p, cycle) -> None:
        p.text(str(self))


@dataclass
class Preview:
    """Registered drawings (or why there are none) and where each usable anchor landed.

    ``anchor_points`` maps an anchor id to its point index in the registered drawings'
    ``points`` (the same index in every drawing).
    """

    drawings: list[Drawing] | None
    anchor_points: dict[int, int]
    error: str | None


def ignored_text(message: str) -> str:
    """The report's words for the elements of a file that are not curves (read_svg's warning)."""
    items = message.split(": ", 1)[-1]
    n = len(re.findall(r"<[A-Za-z]", items))
    return (
        f"Ignored {plural(n, 'element')} that {'is' if n == 1 else 'are'} not a curve: {items}. If "
        f"{'it' if n == 1 else 'they'} should be part of the drawing, convert {'it' if n == 1 else 'them'} "
        "to paths in your drawing program (Inkscape: Path > Object to Path)."
    )


def edit_text(record: dict) -> str:
    """An edit in plain words (file curves numbered as in the file, from 0)."""
    if record["action"] == "merge":
        a, b = record["curves"]
        return f"merged file curves {a} and {b}"
    if record["action"] == "split":
        return f"split file curve {record['curve']} at {record['at']:.0%} of its length"
    return f"dropped file curve {record['curve']}"


def undo_text(names, drawing: int, result: dict) -> str:
    """What ``ImportSession.undo_edit`` did (its ``result`` for ``drawing``), in plain words."""
    words = f"Undid the last edit of {names[drawing]}: {edit_text(result)}."
    undone = list(result["undone"])
    undone.pop(next(i for i, (k, _) in enumerate(undone) if k == drawing))  # the drawing's own last edit
    others = [f"{names[k]}: {edit_text(r)}" for k, r in undone]
    if others:
        words += f" Undone with it (applied together): {'; '.join(others)}."
    if result["restored"]:
        words += " The curve order, directions, starts and anchors are as they were before."
    else:
        words += " The curves changed since, so the anchors were carried back along the curves."
    gone = result["anchors_removed"]
    if gone:
        which = ", ".join(map(str, gone))
        words += (
            f" {'Anchors' if len(gone) > 1 else 'Anchor'} {which}, placed after the edit, "
            f"{'were' if len(gone) > 1 else 'was'} removed: not on one curve in every drawing any more."
        )
    return words
