"""What an import session finds, in plain words: issues per drawing, the report, the preview.

Also the phrasing helpers every message of the import uses (`quoted`, `plural`), so that the
report, the errors and the panel speak alike.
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
