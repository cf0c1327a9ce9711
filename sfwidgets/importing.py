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
"""

from __future__ import annotations

import contextlib
import json
import math
import numbers
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np
import traitlets

from .fileio import atomic_write, read_regular_file
from .checks import check_float, is_int
from .geometry.drawing import Drawing
from .geometry.registration import RegistrationError, register
from .geometry.svg_read import MAX_SVG_BYTES, SVGError, SVGWarning, read_svg

__all__ = ["ImportSession", "ImportSessionError", "Issue", "Report", "Preview", "CURVE_COLORS",
           "colour_by_position", "import_state_path", "FORMAT", "VERSION"]

FORMAT = "sfwidgets.import"
VERSION = 1
MAX_STATE_BYTES = 256 * 1024 * 1024
# A closed curve's start "is elsewhere" when it is farther than this from the point matching the
# first drawing's start, in units of the curve's own size (a report note, not an error).
START_GAP = 0.15

# Curve colours by position, the same in every drawing and widget (they cycle after 10).
CURVE_COLORS = ["#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4",
                "#42b4d4", "#d633c2", "#9a6324", "#469990", "#808000"]


class ImportSessionError(ValueError):
    """The session cannot give registered drawings, or a call or a saved state is wrong."""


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
        out = [f"{_q(n)}: {i.text}" for n, issues in zip(self.names, self.drawings) for i in issues
               if i.level == "error"]
        return out + [i.text for i in self.general if i.level == "error"]

    @property
    def ok(self) -> bool:
        """True when there is no error (warnings may remain)."""
        return not self.errors

    def __str__(self) -> str:
        lines = []
        for name, issues in zip(self.names, self.drawings):
            lines.append(f"{_q(name)}:" + ("" if issues else " ok"))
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


@dataclass
class _Source:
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


@dataclass
class _Anchor:
    id: int
    at: dict[int, tuple[int, int | float]]  # source uid -> (file curve, entry along the file curve)


def colour_by_position(drawing: Drawing, width: float = 2.0) -> Drawing:
    """The drawing with curve p stroked in ``CURVE_COLORS[p]`` (no fill), as the import widgets show it."""
    style = [{"stroke": CURVE_COLORS[p % len(CURVE_COLORS)], "fill": "none", "stroke-width": width,
              "stroke-linejoin": "round", "stroke-linecap": "round"} for p in range(len(drawing.curves))]
    return Drawing(drawing.curves, closed=drawing.closed, style=style)


def import_state_path(path) -> Path:
    """The sidecar of a family file: ``<family file>.import.json`` (a sidecar path stays as it is)."""
    path = Path(path)
    return path if path.name.endswith(".import.json") else path.with_name(path.name + ".import.json")


def _q(name: str) -> str:
    return f"\u201c{name}\u201d"


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")



def _cum(points: np.ndarray, closed: bool) -> np.ndarray:
    """Arc length at every vertex (and, for a closed curve, at the return to the first one)."""
    p = np.vstack([points, points[:1]]) if closed and len(points) > 1 else points
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])


class ImportSession(traitlets.HasTraits):
    """The state of one import: sources, curve order, flips, starts, anchors, points_per_curve.

    Parameters
    ----------
    files : SVG file paths (or SVG text) to read, in order.
    drawings : drawings to use as they are (after the files).
    names : names for the drawings given directly (default "drawing N").
    tolerance : flattening tolerance for reading curves, in the files' user units.
    points_per_curve : passed to :func:`sfwidgets.register` (None, an int, or one int per curve).
    """

    version = traitlets.Int(0, help="bumps on every change")
    arrangement = traitlets.Int(0, help="bumps when sources, curve order, flips or starts change")

    def __init__(self, files: Sequence = (), drawings: Sequence[Drawing] = (), names: Sequence[str] | None = None,
                 tolerance: float = 0.1, points_per_curve=None):
        super().__init__()
        self.tolerance = check_float("tolerance", tolerance, minimum=0.0, open_min=True)
        self._sources: list[_Source] = []
        self._anchors: list[_Anchor] = []
        self._next_uid = 0
        self._next_anchor = 0
        self._ppc = None
        self._held = None
        self._preview: tuple[int, Preview] | None = None  # (version, preview) of the last registration
        self.points_per_curve = points_per_curve
        if isinstance(files, (str, os.PathLike, bytes)):
            files = [files]
        for f in files:
            self.add_file(f)
        drawings = list(drawings)
        if names is not None and len(names) != len(drawings):
            raise ValueError(f"names has {len(names)} entries for {len(drawings)} drawings")
        for i, d in enumerate(drawings):
            self.add_drawing(d, name=None if names is None else names[i])

    # ------------------------------------------------------------------ sources
    @property
    def names(self) -> list[str]:
        """The drawings' names (their file names unless given)."""
        return [s.name for s in self._sources]

    @property
    def n_drawings(self) -> int:
        """Number of imported drawings."""
        return len(self._sources)

    def __len__(self) -> int:
        return len(self._sources)

    def __repr__(self) -> str:
        if not self._sources:
            return "ImportSession(no drawings)"
        rep = self.report()
        state = "ready" if rep.ok else f"{_plural(len(rep.errors), 'problem')}"
        return (f"ImportSession({_plural(len(self._sources), 'drawing')}: {', '.join(map(_q, self.names))}; "
                f"{_plural(len(self._anchors), 'anchor')}; {state})")

    def _unique_name(self, name: str) -> str:
        taken = set(self.names)
        if name not in taken:
            return name
        stem, dot, ext = name.rpartition(".")
        stem, ext = (stem, dot + ext) if dot else (name, "")
        n = 2
        while f"{stem} ({n}){ext}" in taken:
            n += 1
        return f"{stem} ({n}){ext}"

    def add_file(self, source, name: str | None = None) -> int:
        """Read an SVG (a path, SVG text or bytes) as a new drawing; returns its index.

        A file that cannot be read is kept too, with the reason in :meth:`report` (remove it
        with :meth:`remove`); a path that does not exist raises FileNotFoundError, and a path
        that is not a regular file (a FIFO, a device) or holds more than ``MAX_SVG_BYTES``
        raises SVGError before anything is read or added.
        """
        if isinstance(source, (bytes, bytearray, memoryview)):
            text, err = _decode(bytes(source))
            default = f"drawing {len(self._sources) + 1}.svg"
        elif isinstance(source, os.PathLike) or (isinstance(source, str) and "<" not in source and "\n" not in source):
            path = Path(source)
            try:
                blob = read_regular_file(path, MAX_SVG_BYTES, error=SVGError)
            except FileNotFoundError:
                raise FileNotFoundError(f"no SVG file at {path}") from None
            text, err = _decode(blob)
            default = path.name
        elif isinstance(source, str):
            text, err = source.lstrip("\ufeff"), None
            default = f"drawing {len(self._sources) + 1}.svg"
        else:
            raise TypeError(f"add_file: expected a path, SVG text or bytes, got {type(source).__name__}")
        if name is not None and not isinstance(name, str):
            raise TypeError(f"name must be a str, got {type(name).__name__}")
        src = _Source(uid=self._new_uid(), name=self._unique_name(name or default), svg=text, data=None,
                      drawing=None, error=err, ignored=None)
        if err is None:
            self._read(src)
        self._append(src)
        return len(self._sources) - 1

    def add_drawing(self, drawing: Drawing, name: str | None = None) -> int:
        """Use a Drawing as a new source (curves in its own order); returns its index."""
        if not isinstance(drawing, Drawing):
            raise TypeError(f"add_drawing: expected a sfwidgets.Drawing, got {type(drawing).__name__}")
        src = _Source(uid=self._new_uid(), name=self._unique_name(name or f"drawing {len(self._sources) + 1}"),
                      svg=None, data=drawing.to_dict(), drawing=drawing, error=None, ignored=None)
        self._reset_arrangement(src)
        self._append(src)
        return len(self._sources) - 1

    def remove(self, drawing: int) -> None:
        """Remove a drawing (and its points from every anchor)."""
        src = self._source(drawing, usable=False)
        self._sources.remove(src)
        for a in self._anchors:
            a.at.pop(src.uid, None)
        self._changed(arrangement=True)

    def _new_uid(self) -> int:
        self._next_uid += 1
        return self._next_uid - 1

    def _read(self, src: _Source) -> None:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", SVGWarning)
            try:
                src.drawing = read_svg(src.svg, tolerance=self.tolerance)
            except SVGError as e:
                src.error = _strip_name(str(e))
        ignored = [str(w.message) for w in caught if issubclass(w.category, SVGWarning)]
        src.ignored = "; ".join(_strip_name(m) for m in ignored) or None
        for w in caught:  # any other warning is not ours to swallow
            if not issubclass(w.category, SVGWarning):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        self._reset_arrangement(src)

    @staticmethod
    def _reset_arrangement(src: _Source) -> None:
        n = len(src.drawing.curves) if src.drawing is not None else 0
        src.order, src.flipped, src.start = list(range(n)), [False] * n, [0] * n

    def _append(self, src: _Source) -> None:
        self._sources.append(src)
        self._changed(arrangement=True)

    def _changed(self, arrangement: bool = False) -> None:
        if self._held is not None:  # inside batch(): one notification at its end
            self._held[0] = True
            self._held[1] = self._held[1] or arrangement
            return
        with self.hold_trait_notifications():
            if arrangement:
                self.arrangement += 1
            self.version += 1

    @contextlib.contextmanager
    def batch(self):
        """Make several changes with one notification (``version`` bumps once) at the end."""
        if self._held is not None:
            yield
            return
        self._held = [False, False]
        try:
            yield
        finally:
            changed, arrangement = self._held
            self._held = None
            if changed:
                self._changed(arrangement=arrangement)

    def _source(self, drawing, usable: bool = True) -> _Source:
        if not is_int(drawing) or not 0 <= drawing < len(self._sources):
            raise IndexError(f"drawing index {drawing!r} is out of range (the session has "
                             f"{_plural(len(self._sources), 'drawing')})")
        src = self._sources[int(drawing)]
        if usable and src.drawing is None:
            raise ImportSessionError(f"drawing {drawing} ({_q(src.name)}) could not be read: {src.error}")
        return src

    def _file_curve(self, src: _Source, curve) -> int:
        n = len(src.drawing.curves)
        if not is_int(curve) or not 0 <= curve < n:
            raise IndexError(f"{_q(src.name)}: file curve {curve!r} is out of range (the file has "
                             f"{_plural(n, 'curve')}, 0..{n - 1})")
        return int(curve)

    def source_drawing(self, drawing: int) -> Drawing | None:
        """The drawing as read from its file (None if it could not be read)."""
        return self._source(drawing, usable=False).drawing

    def uid(self, drawing: int) -> int:
        """A drawing's id, which stays the same when other drawings are removed (the widgets use it)."""
        return self._source(drawing, usable=False).uid

    def index_of(self, uid) -> int | None:
        """The index of the drawing with this id, or None if there is none (any longer)."""
        for k, s in enumerate(self._sources):
            if s.uid == uid:
                return k
        return None

    # ------------------------------------------------------------------ arrangement
    def order(self, drawing: int) -> list[int]:
        """The file curves of a drawing in their arranged order (curve 1 first)."""
        return list(self._source(drawing).order)

    def flipped(self, drawing: int) -> list[bool]:
        """Per file curve: is it travelled the other way?"""
        return list(self._source(drawing).flipped)

    def starts(self, drawing: int) -> list[int]:
        """Per file curve: the point (index in the file curve) a closed curve starts at."""
        return list(self._source(drawing).start)

    def left_out(self, drawing: int) -> list[int]:
        """The file curves of a drawing that are not used."""
        src = self._source(drawing)
        used = set(src.order)
        return [c for c in range(len(src.drawing.curves)) if c not in used]

    def set_order(self, drawing: int, order: Sequence[int]) -> None:
        """Arrange a drawing's curves: ``order[p]`` is the file curve at position p (others are left out)."""
        src = self._source(drawing)
        try:
            new = [self._file_curve(src, c) for c in order]
        except TypeError:
            raise TypeError(f"order must be a sequence of file curve indices, got {order!r}") from None
        if len(set(new)) != len(new):
            dup = next(c for c in new if new.count(c) > 1)
            raise ValueError(f"{_q(src.name)}: order lists file curve {dup} twice: {new}")
        if not new:
            raise ValueError(f"{_q(src.name)}: order must keep at least one curve")
        if new != src.order:
            src.order = new
            self._changed(arrangement=True)

    def place(self, drawing: int, curve: int, position: int) -> None:
        """Put file curve ``curve`` at ``position``; the curve that was there takes its old place.

        A left-out curve placed this way is used again and the one it replaces is left out.
        """
        src = self._source(drawing)
        curve = self._file_curve(src, curve)
        n = len(src.order)
        if not is_int(position) or not 0 <= position < n:
            raise IndexError(f"{_q(src.name)}: position {position!r} is out of range (0..{n - 1})")
        order = list(src.order)
        other = order[position]
        if curve in order:
            order[order.index(curve)] = other
        order[position] = curve
        self.set_order(drawing, order)

    def leave_out(self, drawing: int, curve: int) -> None:
        """Do not use file curve ``curve`` (the curves after it move up one position)."""
        src = self._source(drawing)
        curve = self._file_curve(src, curve)
        if curve in src.order:
            self.set_order(drawing, [c for c in src.order if c != curve])

    def use(self, drawing: int, curve: int, position: int | None = None) -> None:
        """Use a left-out file curve again, at ``position`` (default: last)."""
        src = self._source(drawing)
        curve = self._file_curve(src, curve)
        if curve in src.order:
            return
        order = list(src.order)
        position = len(order) if position is None else position
        if not is_int(position) or not 0 <= position <= len(order):
            raise IndexError(f"{_q(src.name)}: position {position!r} is out of range (0..{len(order)})")
        order.insert(int(position), curve)
        self.set_order(drawing, order)

    def flip(self, drawing: int, curve: int, flipped: bool | None = None) -> None:
        """Travel file curve ``curve`` the other way (``flipped=None`` toggles)."""
        src = self._source(drawing)
        curve = self._file_curve(src, curve)
        new = (not src.flipped[curve]) if flipped is None else bool(flipped)
        if new != src.flipped[curve]:
            src.flipped[curve] = new
            self._changed(arrangement=True)

    def set_start(self, drawing: int, curve: int, point: int) -> None:
        """Start closed file curve ``curve`` at its point ``point`` (an index into the file curve)."""
        src = self._source(drawing)
        curve = self._file_curve(src, curve)
        n = len(src.drawing.curves[curve])
        if not src.drawing.closed[curve]:
            raise ValueError(f"{_q(src.name)}: file curve {curve} is open; only a closed curve has a start "
                             "to choose (flip an open curve to swap its ends)")
        if not is_int(point) or not 0 <= point < n:
            raise IndexError(f"{_q(src.name)}: point {point!r} is out of range (file curve {curve} has {n} points)")
        if src.start[curve] != point:
            src.start[curve] = int(point)
            self._changed(arrangement=True)

    def arranged(self, drawing: int) -> Drawing:
        """The drawing with its curves in order, flipped and started as set (before registration)."""
        src = self._source(drawing)
        d = src.drawing
        curves = [self._arranged_curve(src, c) for c in src.order]
        return Drawing(curves, closed=[d.closed[c] for c in src.order], style=[d.style[c] for c in src.order])

    def arranged_drawings(self) -> list[Drawing]:
        """Every drawing with its curves in the chosen order, flips and starts applied."""
        return [self.arranged(k) for k in range(len(self._sources))]

    @staticmethod
    def _arranged_curve(src: _Source, c: int) -> np.ndarray:
        pts = src.drawing.curves[c]
        if src.drawing.closed[c]:
            s = src.start[c]
            if src.flipped[c]:  # backwards from the start: point j is file point (s - j) mod n
                return pts[(s - np.arange(len(pts))) % len(pts)]
            return np.roll(pts, -s, axis=0)
        return pts[::-1].copy() if src.flipped[c] else pts.copy()

    # ------------------------------------------------------------------ entries along a curve
    def _to_arranged(self, src: _Source, c: int, entry):
        """A file-curve entry (index or arc fraction) as the same point's entry on the arranged curve."""
        pts, closed = src.drawing.curves[c], src.drawing.closed[c]
        n, flipped = len(pts), src.flipped[c]
        if is_int(entry):
            if closed:
                r = (entry - src.start[c]) % n
                return int((-r) % n if flipped else r)
            return int(n - 1 - entry if flipped else entry)
        if closed:
            cum = _cum(pts, True)
            r = (float(entry) - (float(cum[src.start[c]] / cum[-1]) if cum[-1] > 0 else 0.0)) % 1.0
            r = (-r) % 1.0 if flipped else r
            return 0.0 if r >= 1.0 else r
        r = 1.0 - float(entry) if flipped else float(entry)
        return n - 1 if r >= 1.0 else r

    def _from_arranged(self, src: _Source, c: int, entry):
        """Inverse of _to_arranged."""
        pts, closed = src.drawing.curves[c], src.drawing.closed[c]
        n, flipped = len(pts), src.flipped[c]
        if is_int(entry):
            if closed:
                r = (-entry) % n if flipped else entry
                return int((r + src.start[c]) % n)
            return int(n - 1 - entry if flipped else entry)
        if closed:
            cum = _cum(pts, True)
            r = (-float(entry)) % 1.0 if flipped else float(entry)
            f = (r + (float(cum[src.start[c]] / cum[-1]) if cum[-1] > 0 else 0.0)) % 1.0
            return 0.0 if f >= 1.0 else f
        f = 1.0 - float(entry) if flipped else float(entry)
        return n - 1 if f >= 1.0 else f

    @staticmethod
    def _check_entry(src: _Source, position: int, c: int, entry, where: str):
        n = len(src.drawing.curves[c])
        if is_int(entry):
            if not 0 <= entry < n:
                raise IndexError(f"{where}: point index {entry} is out of range (curve {position + 1} of "
                                 f"{_q(src.name)} has {n} points)")
            return int(entry)
        if isinstance(entry, numbers.Real) and not isinstance(entry, bool):
            f = float(entry)
            if not (math.isfinite(f) and 0.0 <= f < 1.0):
                raise ValueError(f"{where}: arc-length fraction {entry!r} is outside [0, 1)")
            return f
        raise TypeError(f"{where}: expected a point index (int) or an arc-length fraction (float), got {entry!r}")

    def point_of(self, drawing: int, position: int, entry) -> np.ndarray:
        """Where an entry (point index or arc fraction) is on an arranged curve: an (x, y) array."""
        src = self._source(drawing)
        if not is_int(position) or not 0 <= position < len(src.order):
            raise IndexError(f"{_q(src.name)}: position {position!r} is out of range (0..{len(src.order) - 1})")
        pts = self._arranged_curve(src, src.order[position])
        entry = self._check_entry(src, position, src.order[position], entry, f"{_q(src.name)}")
        if is_int(entry):
            return pts[entry].copy()
        closed = src.drawing.closed[src.order[position]]
        cum = _cum(pts, closed)
        p = np.vstack([pts, pts[:1]]) if closed else pts
        s = entry * cum[-1]
        return np.array([np.interp(s, cum, p[:, 0]), np.interp(s, cum, p[:, 1])])

    # ------------------------------------------------------------------ anchors
    def add_anchor(self, curve: int, points: Sequence) -> int:
        """Add an anchor on arranged curve ``curve`` (a position): one entry per drawing; returns its id.

        An entry is a point index of the arranged curve (int) or a fraction of its arc length
        in [0, 1) (float), as in :func:`sfwidgets.register`.
        """
        srcs = [self._source(k) for k in range(len(self._sources))]
        if not srcs:
            raise ImportSessionError("add_anchor: the session has no drawings")
        points = list(points)
        if len(points) != len(srcs):
            raise ValueError(f"add_anchor: {len(points)} points for {_plural(len(srcs), 'drawing')} "
                             "(one point per drawing)")
        at = {}
        for k, (src, entry) in enumerate(zip(srcs, points)):
            if not is_int(curve) or not 0 <= curve < len(src.order):
                raise IndexError(f"add_anchor: curve {curve!r} is out of range ({_q(src.name)} has "
                                 f"{_plural(len(src.order), 'curve')} in use)")
            c = src.order[curve]
            entry = self._check_entry(src, curve, c, entry, f"add_anchor, {_q(src.name)}")
            at[src.uid] = (c, self._from_arranged(src, c, entry))
        anchor = _Anchor(id=self._next_anchor, at=at)
        self._next_anchor += 1
        self._anchors.append(anchor)
        self._changed()
        return anchor.id

    def _anchor(self, anchor_id) -> _Anchor:
        for a in self._anchors:
            if a.id == anchor_id and is_int(anchor_id):
                return a
        raise KeyError(f"there is no anchor with id {anchor_id!r} (ids: {[a.id for a in self._anchors]})")

    def move_anchor(self, anchor_id: int, drawing: int, point) -> None:
        """Move an anchor's point in one drawing along its curve (an arranged index or arc fraction)."""
        a = self._anchor(anchor_id)
        src = self._source(drawing)
        if src.uid not in a.at:
            raise ImportSessionError(f"anchor {self.anchor_label(anchor_id)} has no point in {_q(src.name)} to move")
        c = a.at[src.uid][0]
        if c not in src.order:
            raise ImportSessionError(f"anchor {self.anchor_label(anchor_id)} is on a curve that is left out of "
                                     f"{_q(src.name)}")
        entry = self._check_entry(src, src.order.index(c), c, point, f"move_anchor, {_q(src.name)}")
        new = (c, self._from_arranged(src, c, entry))
        if a.at[src.uid] != new:
            a.at[src.uid] = new
            self._changed()

    def delete_anchor(self, anchor_id: int) -> None:
        """Remove the anchor with this id."""
        self._anchors.remove(self._anchor(anchor_id))
        self._changed()

    def clear_anchors(self) -> None:
        """Remove every anchor."""
        if self._anchors:
            self._anchors = []
            self._changed()

    def anchor_label(self, anchor_id) -> int:
        """The number an anchor is shown with (1, 2, ...: its place in the list)."""
        for i, a in enumerate(self._anchors):
            if a.id == anchor_id:
                return i + 1
        raise KeyError(f"there is no anchor with id {anchor_id!r}")

    @property
    def anchors(self) -> list[dict]:
        """Every anchor in arranged coordinates: {"id", "label", "curve" (position or None), "points"}.

        ``points`` has one entry per drawing (None where the anchor has no usable point);
        ``curve`` is None when the points are not on one position (then the anchor is not used).
        """
        out = []
        for i, a in enumerate(self._anchors):
            positions, entries = [], []
            for src in self._sources:
                hit = a.at.get(src.uid)
                if src.drawing is None or hit is None or hit[0] not in src.order:
                    positions.append(None)
                    entries.append(None)
                    continue
                c, e = hit
                positions.append(src.order.index(c))
                entries.append(self._to_arranged(src, c, e))
            same = len(set(positions)) == 1 and positions[0] is not None
            out.append({"id": a.id, "label": i + 1, "curve": positions[0] if same else None,
                        "positions": positions, "points": entries})
        return out

    def register_anchors(self) -> tuple[list, list[int]]:
        """The usable anchors in :func:`sfwidgets.register`'s format, and their ids."""
        pairs, ids = [], []
        for a in self.anchors:
            if a["curve"] is not None and all(e is not None for e in a["points"]):
                pairs.append((a["curve"], list(a["points"])))
                ids.append(a["id"])
        return pairs, ids

    # ------------------------------------------------------------------ points per curve
    @property
    def points_per_curve(self):
        """Points per curve after registration: None (the most any drawing has), an int, or one int per curve."""
        return self._ppc

    @points_per_curve.setter
    def points_per_curve(self, value):
        if value is None:
            new = None
        elif is_int(value):
            if value < 1:
                raise ValueError(f"points_per_curve must be a positive int, got {value}")
            new = int(value)
        elif isinstance(value, (list, tuple)):
            if not value or not all(is_int(v) and v >= 1 for v in value):
                raise ValueError(f"points_per_curve must list positive ints (one per curve), got {value!r}")
            new = [int(v) for v in value]
        else:
            raise TypeError(f"points_per_curve must be None, a positive int or a list of them, got {value!r}")
        if new != self._ppc:
            self._ppc = new
            self._changed()

    # ------------------------------------------------------------------ reports
    def report(self) -> Report:
        """What does not match, in plain words, next to the drawing it concerns.

        Includes why registration fails (anchors out of order, too few points, ...) once the
        curves themselves match.
        """
        rep = self._check()
        if rep.ok and self._sources:
            error = self.preview().error
            if error:
                rep.general.append(Issue("error", error))
        return rep

    def _check(self) -> Report:
        per = [[] for _ in self._sources]
        general: list[Issue] = []
        usable = [k for k, s in enumerate(self._sources) if s.drawing is not None]
        for k, src in enumerate(self._sources):
            if src.error is not None:
                per[k].append(Issue("error", f"This file cannot be used: {src.error}. Remove it, or fix it in "
                                             "your drawing program and upload it again."))
            if src.ignored is not None:
                per[k].append(Issue("warning", _ignored_text(src.ignored)))
            if src.drawing is not None:
                left = len(src.drawing.curves) - len(src.order)
                if left:
                    per[k].append(Issue("note", f"{_plural(left, 'curve')} of this file "
                                                f"{'is' if left == 1 else 'are'} left out (drawn grey)."))
        if usable:
            ref = usable[0]
            rsrc = self._sources[ref]
            rclosed = [rsrc.drawing.closed[c] for c in rsrc.order]
            for k in usable[1:]:
                src = self._sources[k]
                n, m = len(src.order), len(rsrc.order)
                if n != m:
                    fix = ("leave out the extra curves" if n > m else "use the left-out curves, or draw the "
                           "missing ones in your drawing program")
                    per[k].append(Issue("error", f"It has {_plural(n, 'curve')} in use, {_q(rsrc.name)} has {m}. "
                                                 f"Every drawing needs the same curves: {fix}."))
                for p, c in enumerate(src.order[:m]):
                    mine = src.drawing.closed[c]
                    if mine != rclosed[p]:
                        per[k].append(Issue("error", f"Curve {p + 1} is {'closed' if mine else 'open'} here but "
                                                     f"{'closed' if rclosed[p] else 'open'} in {_q(rsrc.name)}. "
                                                     "Put the matching curve at this position."))
                if not any(i.level == "error" for i in per[k]):  # notes only once the curves match
                    per[k].extend(self._orientation_notes(ref, k))
        if not self._sources:
            general.append(Issue("error", "No drawings yet: upload SVG files or pass their paths."))
        elif len(self._sources) == 1:
            general.append(Issue("note", "One drawing so far: a family needs at least two."))
        general.extend(self._anchor_issues())
        ppc = self._ppc
        if isinstance(ppc, list) and usable and len(ppc) != len(self._sources[usable[0]].order):
            general.append(Issue("error", f"points_per_curve lists {len(ppc)} counts but the drawings have "
                                          f"{_plural(len(self._sources[usable[0]].order), 'curve')}."))
        return Report(self.names, per, general)

    # ------------------------------------------------------------------ directions and starts
    @staticmethod
    def _normalized(points: np.ndarray) -> np.ndarray:
        """A curve moved and scaled so that its bounding box is centred at 0 with the larger side 1."""
        lo, hi = points.min(axis=0), points.max(axis=0)
        return (points - (lo + hi) / 2) / (float(max(hi - lo)) or 1.0)

    def _orientation(self, ref: int, k: int):
        """Per shared position of drawing k: (runs the other way?, file point nearest to the reference's start).

        Curves are compared in their own bounding boxes, so a curve that moved or grew between
        the drawings still compares with itself.
        """
        rsrc, src = self._sources[ref], self._sources[k]
        out = []
        for p, (rc, c) in enumerate(zip(rsrc.order, src.order)):
            closed = src.drawing.closed[c]
            a = self._normalized(self._arranged_curve(rsrc, rc))
            b = self._normalized(self._arranged_curve(src, c))
            if closed != rsrc.drawing.closed[rc]:
                out.append((False, None, 0.0))
            elif closed:
                # the sign of the shoelace area is the direction of travel round the curve
                area = [float(np.sum(q[:, 0] * np.roll(q[:, 1], -1) - np.roll(q[:, 0], -1) * q[:, 1]))
                        for q in (a, b)]
                here = self._normalized(src.drawing.curves[c])
                nearest = int(np.argmin(np.linalg.norm(here - a[0], axis=1)))
                gap = float(np.linalg.norm(here[nearest] - here[src.start[c]]))
                out.append((area[0] * area[1] < 0, nearest if gap > 0 else None, gap))
            else:
                same = np.linalg.norm(a[0] - b[0]) + np.linalg.norm(a[-1] - b[-1])
                swapped = np.linalg.norm(a[0] - b[-1]) + np.linalg.norm(a[-1] - b[0])
                out.append((bool(swapped < same), None, 0.0))
        return out

    def _orientation_notes(self, ref: int, k: int) -> list[Issue]:
        anchored = {a["curve"] for a in self.anchors if a["curve"] is not None}
        notes = []
        rname = _q(self._sources[ref].name)
        for p, (reverse, nearest, gap) in enumerate(self._orientation(ref, k)):
            if reverse:
                notes.append(Issue("note", f"Curve {p + 1} seems to run the other way than in {rname}: flip it "
                                           "if so."))
            if nearest is not None and p not in anchored and gap > START_GAP:
                notes.append(Issue("note", f"Curve {p + 1} starts at another place than in {rname}: set its "
                                               "start (or place anchors on it) so the drawings correspond."))
        return notes

    def match_first(self) -> None:
        """Guess directions and starts from drawing 0.

        Flips the curves that seem to run the other way and starts each closed curve at the
        point nearest to where drawing 0's starts (curves compared in their own bounding boxes).
        A guess from positions only: check it in the panel. Curves at positions beyond another
        drawing's curve count are left as they are.
        """
        for k in range(len(self._sources)):
            self._source(k)  # every drawing must be readable
        with self.batch():
            for k in range(1, len(self._sources)):
                src = self._sources[k]
                for p, (reverse, _, _) in enumerate(self._orientation(0, k)):
                    if reverse:
                        self.flip(k, src.order[p])
                for p, (_, nearest, _) in enumerate(self._orientation(0, k)):
                    if nearest is not None:
                        self.set_start(k, src.order[p], nearest)

    def _anchor_issues(self) -> list[Issue]:
        issues = []
        for a in self.anchors:
            label = a["label"]
            missing = [self._sources[k].name for k, e in enumerate(a["points"]) if e is None
                       and self._sources[k].drawing is not None]
            raw = self._anchors[label - 1].at
            left = [s.name for s in self._sources if s.drawing is not None and s.uid in raw
                    and raw[s.uid][0] not in s.order]
            if left:
                issues.append(Issue("warning", f"Anchor {label} is on a curve that is left out of "
                                               f"{', '.join(map(_q, left))}, so it is not used. Delete it or use "
                                               "that curve again."))
            elif missing:
                issues.append(Issue("warning", f"Anchor {label} has no point in {', '.join(map(_q, missing))} "
                                               "(the drawing came after the anchor), so it is not used. Delete it "
                                               "and place it again."))
            elif a["curve"] is None:
                where = [f"curve {p + 1} in {_q(s.name)}" for p, s in zip(a["positions"], self._sources)
                         if p is not None]
                issues.append(Issue("warning", f"Anchor {label} is on {' but on '.join(where)}: the curves were "
                                               "reordered after it was placed, so it is not used. Delete it and "
                                               "place it again."))
        return issues

    # ------------------------------------------------------------------ registration
    def preview(self) -> Preview:
        """Registered drawings and the anchors' point indices, or the reason registration is not possible."""
        if self._preview is not None and self._preview[0] == self.version:
            return self._preview[1]
        result = self._register()
        self._preview = (self.version, result)
        return result

    def _register(self) -> Preview:
        rep = self._check()
        if rep.errors:
            return Preview(None, {}, " ".join(rep.errors))
        drawings = self.arranged_drawings()
        pairs, ids = self.register_anchors()
        try:
            out = register(drawings, points_per_curve=self._ppc, anchors=pairs or None, align_closed=False)
        except RegistrationError as e:
            return Preview(None, {}, self._explain(str(e), ids))
        return Preview(out, self._anchor_points(drawings, out, pairs, ids), None)

    def registered(self) -> list[Drawing]:
        """The registered drawings (same curves and point counts; anchors on common point indices).

        Raises :class:`ImportSessionError` with every problem in plain words when the drawings
        do not match yet.
        """
        p = self.preview()
        if p.drawings is None:
            raise ImportSessionError(f"cannot register the drawings: {p.error}")
        return p.drawings

    def _explain(self, message: str, ids: list[int]) -> str:
        """register()'s message with its 0-based drawings, curves and anchors in the panel's words."""
        names = self.names

        def repl(m):
            if m.group(1) is not None:
                a = int(m.group(1))
                return f"anchor {self.anchor_label(ids[a])}" if a < len(ids) else m.group(0)
            if m.group(2) is not None:
                k = int(m.group(2))
                return _q(names[k]) if k < len(names) else m.group(0)
            return f"curve {int(m.group(3)) + 1}"

        text = re.sub(r"anchors\[(\d+)\]|drawing (\d+)|curve (\d+)", repl, message)
        text = text[0].upper() + text[1:]
        if "too few" in text:
            return f"{text}: raise points per curve (or leave it automatic)."
        if "anchor" in text:
            return f"The anchors do not fit together. {text}: move or delete one of them."
        return f"Registration failed: {text}."

    def _anchor_points(self, drawings, out, pairs, ids) -> dict[int, int]:
        """Point index of every usable anchor in the registered drawings (checked in every drawing)."""
        found = {}
        offsets = out[0].offsets
        for (c, entries), aid in zip(pairs, ids):
            targets = np.array([self.point_of(k, c, e) for k, e in enumerate(entries)])  # (n_d, 2)
            curves = np.stack([d.curves[c] for d in out])  # (n_d, m, 2)
            dist = np.linalg.norm(curves - targets[:, None, :], axis=2).max(axis=0)
            j = int(np.argmin(dist))
            scale = max(1.0, float(np.abs(curves).max()))
            if dist[j] <= 1e-9 * scale:
                found[aid] = int(offsets[c] + j)
        return found

    def to_family(self, **kwargs):
        """A new :class:`sfwidgets.Family` of the registered drawings (names: the files' names).

        Keyword arguments go to ``Family`` (rendering, strategy, seed, oracle, max_level, names).
        """
        from .family import Family

        drawings = self.registered()
        if len(drawings) < 2:
            raise ImportSessionError(f"a family needs at least 2 drawings, the session has {len(drawings)}")
        kwargs.setdefault("names", [re.sub(r"\.svg$", "", n, flags=re.I) for n in self.names])
        return Family(drawings, **kwargs)

    # ------------------------------------------------------------------ plain data
    def to_dict(self) -> dict:
        """The whole session as JSON-ready data (files as SVG text)."""
        sources = []
        kept = [s for s in self._sources if s.svg is not None or s.data is not None]  # not undecodable bytes
        for s in kept:
            item = {"name": s.name}
            if s.svg is not None:
                item["svg"] = s.svg
            else:
                item["drawing"] = s.data
            item.update(order=list(s.order), flipped=list(s.flipped), start=list(s.start))
            sources.append(item)
        anchors = [[list(a.at[s.uid]) if s.uid in a.at else None for s in kept] for a in self._anchors]
        return {"format": FORMAT, "version": VERSION, "tolerance": self.tolerance,
                "points_per_curve": self._ppc, "sources": sources, "anchors": anchors}

    @classmethod
    def from_dict(cls, data: dict, where: str = "import state") -> "ImportSession":
        """A session from :meth:`to_dict` data; raises ImportSessionError naming the bad field."""
        def fail(msg):
            raise ImportSessionError(f"{where}: {msg}")

        if not isinstance(data, dict):
            fail("expected a JSON object")
        if data.get("format") != FORMAT:
            fail(f"not an import state (format is {data.get('format')!r}, expected {FORMAT!r})")
        if data.get("version") != VERSION:
            fail(f"unsupported version {data.get('version')!r}; this sfwidgets reads version {VERSION}")
        for key, typ in (("sources", list), ("anchors", list)):
            if not isinstance(data.get(key), typ):
                fail(f"field {key!r} should be a list")
        try:
            session = cls(tolerance=data.get("tolerance", 0.1), points_per_curve=data.get("points_per_curve"))
        except (TypeError, ValueError) as e:
            fail(str(e))
        for i, item in enumerate(data["sources"]):
            here = f"sources[{i}]"
            if not isinstance(item, dict) or not isinstance(item.get("name"), str):
                fail(f"{here} should be an object with a name")
            if isinstance(item.get("svg"), str) == isinstance(item.get("drawing"), dict):
                fail(f"{here} ({_q(item['name'])}) needs either svg text or a drawing")
            if "svg" in item:
                k = session.add_file(item["svg"], name=item["name"])
            else:
                try:
                    d = Drawing.from_dict(item["drawing"])
                except (KeyError, TypeError, ValueError) as e:
                    fail(f"{here} ({_q(item['name'])}): the drawing is not valid: {e}")
                k = session.add_drawing(d, name=item["name"])
            src = session._sources[k]
            if src.drawing is None:
                continue  # the report says why; its arrangement has nothing to apply to
            n = len(src.drawing.curves)
            try:
                flipped, start = item.get("flipped", [False] * n), item.get("start", [0] * n)
                if not (isinstance(flipped, list) and len(flipped) == n and all(isinstance(f, bool) for f in flipped)):
                    raise ValueError(f"flipped should be {n} true/false values, got {flipped!r}")
                if not (isinstance(start, list) and len(start) == n and all(is_int(v) for v in start)):
                    raise ValueError(f"start should be {n} point indices, got {start!r}")
                for c, (f, s) in enumerate(zip(flipped, start)):
                    session.flip(k, c, f)
                    if s and src.drawing.closed[c]:
                        session.set_start(k, c, s)
                    elif s:
                        raise ValueError(f"start[{c}] is {s} but file curve {c} is open")
                session.set_order(k, item.get("order", list(range(n))))
            except (TypeError, ValueError, IndexError) as e:
                fail(f"{here} ({_q(item['name'])}): {e}")
        for j, row in enumerate(data["anchors"]):
            if not isinstance(row, list) or len(row) != len(session._sources):
                fail(f"anchors[{j}] should have one entry per source ({len(session._sources)})")
            at = {}
            for src, entry in zip(session._sources, row):
                if entry is None or src.drawing is None:
                    continue
                ok = isinstance(entry, list) and len(entry) == 2 and is_int(entry[0])
                if not ok or not 0 <= entry[0] < len(src.drawing.curves):
                    fail(f"anchors[{j}]: bad entry {entry!r} for {_q(src.name)} (expected [file curve, point])")
                c = int(entry[0])
                try:
                    e = cls._check_entry(src, src.order.index(c) if c in src.order else c, c, entry[1],
                                         f"anchors[{j}]")
                except (TypeError, ValueError, IndexError) as e:
                    fail(str(e))
                at[src.uid] = (c, e)
            session._anchors.append(_Anchor(id=session._next_anchor, at=at))
            session._next_anchor += 1
        session._changed()
        return session

    def save(self, path) -> Path:
        """Write the session beside a family file as ``<path>.import.json`` (atomic); returns that path."""
        target = import_state_path(path)
        text = json.dumps(self.to_dict(), separators=(",", ":"), allow_nan=False)
        atomic_write(target, text.encode("utf-8"), error=ImportSessionError)
        return target

    @classmethod
    def load(cls, path) -> "ImportSession":
        """Read ``<path>.import.json`` (``path`` is the family file or the sidecar itself)."""
        target = import_state_path(path)
        try:
            blob = read_regular_file(target, MAX_STATE_BYTES, error=ImportSessionError)
        except FileNotFoundError:
            raise FileNotFoundError(f"no import state at {target} (save one with save_import_state)") from None
        try:
            data = json.loads(blob.decode("utf-8"), parse_constant=_reject_constant)
        except (UnicodeDecodeError, ValueError, RecursionError) as e:
            raise ImportSessionError(f"{target}: not valid JSON ({e})") from None
        return cls.from_dict(data, where=str(target))


def _reject_constant(name):
    raise ValueError(f"non-standard JSON constant {name}")


def _decode(data: bytes) -> tuple[str | None, str | None]:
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


def _strip_name(message: str) -> str:
    """read_svg's message without its leading "<name>: " (the panel shows the name already)."""
    return re.sub(r"^(<svg text>|[^:\n]*\.svg): ", "", message, count=1)


def _ignored_text(message: str) -> str:
    items = message.split(": ", 1)[-1]
    n = len(re.findall(r"<[A-Za-z]", items))
    return (f"Ignored {_plural(n, 'element')} that {'is' if n == 1 else 'are'} not a curve: {items}. If "
            f"{'it' if n == 1 else 'they'} should be part of the drawing, convert {'it' if n == 1 else 'them'} "
            "to paths in your drawing program (Inkscape: Path > Object to Path).")
