"""One imported drawing (a `Source`) and how its file curves are arranged.

A source is an SVG file (kept as text) or a drawing given directly, with per file curve the
arranged order, the flips and each closed curve's start. Its methods turn entries along a
curve (a point index or a fraction of the arc length) between file and arranged coordinates.
Also here: the SVG text of a path, text or bytes (`svg_text`, `decode_svg`), unique names,
the curve colours by position, and where a drawing's edit records leave its file curves
(`kept_curves`, `dropped_curves`: a source's dropped curves are derived from its edits).
"""

from __future__ import annotations

import math
import numbers
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..checks import is_int
from ..fileio import read_regular_file
from ..geometry.drawing import Drawing
from ..geometry.svg_read import MAX_SVG_BYTES, SVGError, SVGWarning, read_svg
from .report import plural, quoted

# Curve colours by position, the same in every drawing and widget (they cycle after 10).
CURVE_COLORS = [
    "#e6194b",
    "#3cb44b",
    "#4363d8",
    "#f58231",
    "#911eb4",
    "#42b4d4",
    "#d633c2",
    "#9a6324",
    "#469990",
    "#808000",
]


def colour_by_position(drawing: Drawing, width: float = 2.0) -> Drawing:
    """The drawing with curve p stroked in ``CURVE_COLORS[p]`` (no fill), as the import widgets show it."""
    style = [
        {
            "stroke": CURVE_COLORS[p % len(CURVE_COLORS)],
            "fill": "none",
            "stroke-width": width,
            "stroke-linejoin": "round",
            "stroke-linecap": "round",
        }
        for p in range(len(drawing.curves))
    ]
    return Drawing(drawing.curves, closed=drawing.closed, style=style)


def arc_lengths(points: np.ndarray, closed: bool) -> np.ndarray:
    """Arc length at every vertex (and, for a closed curve, at the return to the first one)."""
    p = np.vstack([points, points[:1]]) if closed and len(points) > 1 else points
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])


def decode_svg(data: bytes) -> tuple[str | None, str | None]:
    """SVG bytes as text (UTF-8, or the encoding the XML declaration names), or (None, why not)."""
    head = data[:200]
    if head.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    m = re.match(rb"\s*<\?xml[^>]*encoding=[\"']([A-Za-z0-9._-]+)[\"']", data)
    encoding = m.group(1).decode("ascii") if m else "utf-8"
    try:
        text = data.decode(encoding)
    except (LookupError, UnicodeDecodeError) as e:
        return None, f"it is not {encoding} text ({e})"
    if m and encoding.lower().replace("_", "-") not in ("utf-8", "utf8"):
        text = re.sub(r"^(\s*<\?xml[^>]*encoding=[\"'])[A-Za-z0-9._-]+", r"\1utf-8", text, count=1)
    return text, None


def svg_text(source, default_name: str) -> tuple[str | None, str | None, str]:
    """(SVG text or None, why it cannot be read or None, the default name) of a path, SVG text or bytes.

    A path that does not exist raises FileNotFoundError, one that is not a regular file or holds
    more than ``MAX_SVG_BYTES`` SVGError, before anything is read.
    """
    if isinstance(source, (bytes, bytearray, memoryview)):
        return (*decode_svg(bytes(source)), default_name)
    if isinstance(source, os.PathLike) or (isinstance(source, str) and "<" not in source and "\n" not in source):
        path = Path(source)
        try:
            blob = read_regular_file(path, MAX_SVG_BYTES, error=SVGError)
        except FileNotFoundError:
            raise FileNotFoundError(f"no SVG file at {path}") from None
        return (*decode_svg(blob), path.name)
    if isinstance(source, str):
        return source.lstrip("\ufeff"), None, default_name
    raise TypeError(f"add_file: expected a path, SVG text or bytes, got {type(source).__name__}")


def unique_name(name: str, taken) -> str:
    """`name`, or ``"name (2).svg"``, ``"name (3).svg"``, ... when it is taken already."""
    taken = set(taken)
    if name not in taken:
        return name
    stem, dot, ext = name.rpartition(".")
    stem, ext = (stem, dot + ext) if dot else (name, "")
    n = 2
    while f"{stem} ({n}){ext}" in taken:
        n += 1
    return f"{stem} ({n}){ext}"


def strip_name(message: str) -> str:
    """read_svg's message without its leading "<name>: " (the panel shows the name already)."""
    return re.sub(r"^(<svg text>|[^:\n]*\.svg): ", "", message, count=1)


def kept_curves(n: int, record: dict) -> dict[int, int]:
    """File curve -> its index after the edit, for the curves the edit does not change."""
    if record["action"] == "merge":
        a, b = record["curves"]
        return {c: c - (c > b) for c in range(n) if c not in (a, b)}
    if record["action"] == "split":
        c0 = record["curve"]
        return {c: c + (c > c0) for c in range(n) if c != c0}
    return {c: c for c in range(n)}


def dropped_curves(n: int, records) -> set[int]:
    """The file curves left dropped by checked edit ``records`` of a drawing of ``n`` curves as read."""
    dropped: set[int] = set()
    for r in records:
        kept = kept_curves(n, r)
        dropped = {kept[c] for c in dropped}
        if r["action"] == "drop":
            dropped.add(r["curve"])
        n += {"merge": -1, "split": 1}.get(r["action"], 0)
    return dropped


@dataclass
class Source:
    """One drawing of a session: where it came from, what was read, and its arrangement.

    ``order`` lists the file curves in arranged order (the others are left out); ``flipped``
    and ``start`` are per file curve. ``error`` says why the file cannot be used (then
    ``drawing`` is None), ``ignored`` which of its elements are not curves.
    """

    uid: int
    name: str
    svg: str | None
    data: dict | None
    drawing: Drawing | None
    error: str | None
    ignored: str | None
    order: list[int] = field(default_factory=list)
    flipped: list[bool] = field(default_factory=list)
    start: list[int] = field(default_factory=list)
    original: Drawing | None = None  # the curves as read; ``drawing`` has ``edits`` carried out
    edits: list[dict] = field(default_factory=list)  # merges, splits and drops (`curve_edits`), in order
    # file curve -> (output curve, flipped, start) as Match automatically left it: the direction and
    # start the correspondence chose, so the heuristic orientation notes do not contradict it
    matched: dict[int, tuple[int, bool, int]] = field(default_factory=dict)

    @property
    def dropped(self) -> set[int]:
        """The file curves the drops of ``edits`` leave out of Match automatically (derived, never stored)."""
        return dropped_curves(len(self.original.curves), self.edits) if self.edits else set()

    def read(self, tolerance: float) -> None:
        """Read the SVG text into ``drawing`` (or ``error``), the skipped elements into ``ignored``."""
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", SVGWarning)
            try:
                self.drawing = self.original = read_svg(self.svg, tolerance=tolerance)
            except SVGError as e:
                self.error = strip_name(str(e))
        ignored = [str(w.message) for w in caught if issubclass(w.category, SVGWarning)]
        self.ignored = "; ".join(strip_name(m) for m in ignored) or None
        for w in caught:  # any other warning is not ours to swallow
            if not issubclass(w.category, SVGWarning):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        self.reset_arrangement()

    def reset_arrangement(self) -> None:
        """Every file curve in file order, none flipped, closed curves starting at their first point."""
        n = len(self.drawing.curves) if self.drawing is not None else 0
        self.order, self.flipped, self.start = list(range(n)), [False] * n, [0] * n
        self.matched = {}

    def file_curve(self, curve) -> int:
        """``curve`` checked as a file curve index of this drawing."""
        n = len(self.drawing.curves)
        if not is_int(curve) or not 0 <= curve < n:
            raise IndexError(
                f"{quoted(self.name)}: file curve {curve!r} is out of range (the file has "
                f"{plural(n, 'curve')}, 0..{n - 1})"
            )
        return int(curve)

    def arranged_curve(self, c: int) -> np.ndarray:
        """File curve ``c``'s points flipped and started as set."""
        pts = self.drawing.curves[c]
        if self.drawing.closed[c]:
            s = self.start[c]
            if self.flipped[c]:  # backwards from the start: point j is file point (s - j) mod n
                return pts[(s - np.arange(len(pts))) % len(pts)]
            return np.roll(pts, -s, axis=0)
        return pts[::-1].copy() if self.flipped[c] else pts.copy()

    def arranged(self) -> Drawing:
        """The drawing with its curves in order, flipped and started as set (before registration)."""
        d = self.drawing
        curves = [self.arranged_curve(c) for c in self.order]
        return Drawing(curves, closed=[d.closed[c] for c in self.order], style=[d.style[c] for c in self.order])

    def _start_fraction(self, c: int, cum: np.ndarray) -> float:
        return float(cum[self.start[c]] / cum[-1]) if cum[-1] > 0 else 0.0

    def to_arranged(self, c: int, entry):
        """A file-curve entry (index or arc fraction) as the same point's entry on the arranged curve."""
        pts, closed = self.drawing.curves[c], self.drawing.closed[c]
        n, flipped = len(pts), self.flipped[c]
        if is_int(entry):
            if closed:
                r = (entry - self.start[c]) % n
                return int((-r) % n if flipped else r)
            return int(n - 1 - entry if flipped else entry)
        if closed:
            r = (float(entry) - self._start_fraction(c, arc_lengths(pts, True))) % 1.0
            r = (-r) % 1.0 if flipped else r
            return 0.0 if r >= 1.0 else r
        r = 1.0 - float(entry) if flipped else float(entry)
        return n - 1 if r >= 1.0 else r

    def from_arranged(self, c: int, entry):
        """Inverse of `to_arranged`: an arranged-curve entry as the entry along file curve ``c``."""
        pts, closed = self.drawing.curves[c], self.drawing.closed[c]
        n, flipped = len(pts), self.flipped[c]
        if is_int(entry):
            if closed:
                r = (-entry) % n if flipped else entry
                return int((r + self.start[c]) % n)
            return int(n - 1 - entry if flipped else entry)
        if closed:
            r = (-float(entry)) % 1.0 if flipped else float(entry)
            f = (r + self._start_fraction(c, arc_lengths(pts, True))) % 1.0
            return 0.0 if f >= 1.0 else f
        f = 1.0 - float(entry) if flipped else float(entry)
        return n - 1 if f >= 1.0 else f

    def check_entry(self, position: int, c: int, entry, where: str):
        """An entry on file curve ``c`` (shown at ``position``) checked: an int index or a float in [0, 1)."""
        n = len(self.drawing.curves[c])
        if is_int(entry):
            if not 0 <= entry < n:
                raise IndexError(
                    f"{where}: point index {entry} is out of range (curve {position + 1} of "
                    f"{quoted(self.name)} has {n} points)"
                )
            return int(entry)
        if isinstance(entry, numbers.Real) and not isinstance(entry, bool):
            f = float(entry)
            if not (math.isfinite(f) and 0.0 <= f < 1.0):
                raise ValueError(f"{where}: arc-length fraction {entry!r} is outside [0, 1)")
            return f
        raise TypeError(f"{where}: expected a point index (int) or an arc-length fraction (float), got {entry!r}")

    def point_on(self, position: int, entry) -> np.ndarray:
        """Where an entry (point index or arc fraction) is on the arranged curve at ``position``: (x, y)."""
        if not is_int(position) or not 0 <= position < len(self.order):
            raise IndexError(f"{quoted(self.name)}: position {position!r} is out of range (0..{len(self.order) - 1})")
        pts = self.arranged_curve(self.order[position])
        entry = self.check_entry(position, self.order[position], entry, f"{quoted(self.name)}")
        if is_int(entry):
            return pts[entry].copy()
        closed = self.drawing.closed[self.order[position]]
        cum = arc_lengths(pts, closed)
        p = np.vstack([pts, pts[:1]]) if closed else pts
        s = entry * cum[-1]
        return np.array([np.interp(s, cum, p[:, 0]), np.interp(s, cum, p[:, 1])])
