"""`ImportSession`: the state of one import and every decision an author makes while importing.

The session holds the sources (`Source`), the anchors (`Anchor`) and ``points_per_curve``, and
notifies each change (``version``, ``arrangement``) to the widgets that show it. What the
other modules of the package compute, it exposes: the report (`findings`), the direction and
start guesses (`orientation`), the saved state (`state`).
"""

from __future__ import annotations

import contextlib
import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import traitlets

from ..checks import check_float, is_int
from ..family import Family
from ..geometry.drawing import Drawing
from ..geometry.registration import RegistrationError, register
from .anchor_edits import AnchorEdits
from .anchors import Anchor, anchor_points
from .curve_edits import CurveEdits
from .findings import check_points_per_curve, check_sources, explain_registration
from .orientation import orientation
from .report import ImportSessionError, Issue, Preview, Report, plural, quoted
from .sources import Source, svg_text, unique_name
from .state import read_state, restore_session, state_dict, write_state


class ImportSession(AnchorEdits, CurveEdits, traitlets.HasTraits):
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

    def __init__(
        self,
        files: Sequence = (),
        drawings: Sequence[Drawing] = (),
        names: Sequence[str] | None = None,
        tolerance: float = 0.1,
        points_per_curve=None,
    ):
        super().__init__()
        self.tolerance = check_float("tolerance", tolerance, minimum=0.0, open_min=True)
        self._sources: list[Source] = []
        self._anchors: list[Anchor] = []
        self._next_uid = 0
        self._next_anchor = 0
        self._steps = []  # undo steps of the curve edits (`curve_edits.CurveEdits.edit_step`)
        self._step = None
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
        state = "ready" if rep.ok else f"{plural(len(rep.errors), 'problem')}"
        return (
            f"ImportSession({plural(len(self._sources), 'drawing')}: {', '.join(map(quoted, self.names))}; "
            f"{plural(len(self._anchors), 'anchor')}; {state})"
        )

    def add_file(self, source, name: str | None = None) -> int:
        """Read an SVG (a path, SVG text or bytes) as a new drawing; returns its index.

        A file that cannot be read is kept too, with the reason in :meth:`report` (remove it
        with :meth:`remove`); a path that does not exist raises FileNotFoundError, and a path
        that is not a regular file (a FIFO, a device) or holds more than ``MAX_SVG_BYTES``
        raises SVGError before anything is read or added.
        """
        text, err, default = svg_text(source, f"drawing {len(self._sources) + 1}.svg")
        if name is not None and not isinstance(name, str):
            raise TypeError(f"name must be a str, got {type(name).__name__}")
        src = Source(
            uid=self._new_uid(),
            name=unique_name(name or default, self.names),
            svg=text,
            data=None,
            drawing=None,
            error=err,
            ignored=None,
        )
        if err is None:
            src.read(self.tolerance)
        self._append(src)
        return len(self._sources) - 1

    def add_drawing(self, drawing: Drawing, name: str | None = None) -> int:
        """Use a Drawing as a new source (curves in its own order); returns its index."""
        if not isinstance(drawing, Drawing):
            raise TypeError(f"add_drawing: expected a sfwidgets.Drawing, got {type(drawing).__name__}")
        src = Source(
            uid=self._new_uid(),
            name=unique_name(name or f"drawing {len(self._sources) + 1}", self.names),
            svg=None,
            data=drawing.to_dict(),
            drawing=drawing,
            error=None,
            ignored=None,
            original=drawing,
        )
        src.reset_arrangement()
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

    def _append(self, src: Source) -> None:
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

    def _source(self, drawing, usable: bool = True) -> Source:
        if not is_int(drawing) or not 0 <= drawing < len(self._sources):
            raise IndexError(
                f"drawing index {drawing!r} is out of range (the session has {plural(len(self._sources), 'drawing')})"
            )
        src = self._sources[int(drawing)]
        if usable and src.drawing is None:
            raise ImportSessionError(f"drawing {drawing} ({quoted(src.name)}) could not be read: {src.error}")
        return src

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
            new = [src.file_curve(c) for c in order]
        except TypeError:
            raise TypeError(f"order must be a sequence of file curve indices, got {order!r}") from None
        if len(set(new)) != len(new):
            dup = next(c for c in new if new.count(c) > 1)
            raise ValueError(f"{quoted(src.name)}: order lists file curve {dup} twice: {new}")
        if not new:
            raise ValueError(f"{quoted(src.name)}: order must keep at least one curve")
        if new != src.order:
            src.order = new
            self._changed(arrangement=True)

    def place(self, drawing: int, curve: int, position: int) -> None:
        """Put file curve ``curve`` at ``position``; the curve that was there takes its old place.

        A left-out curve placed this way is used again and the one it replaces is left out.
        """
        src = self._source(drawing)
        curve = src.file_curve(curve)
        n = len(src.order)
        if not is_int(position) or not 0 <= position < n:
            raise IndexError(f"{quoted(src.name)}: position {position!r} is out of range (0..{n - 1})")
        order = list(src.order)
        other = order[position]
        if curve in order:
            order[order.index(curve)] = other
        order[position] = curve
        self.set_order(drawing, order)

    def leave_out(self, drawing: int, curve: int) -> None:
        """Do not use file curve ``curve`` (the curves after it move up one position)."""
        src = self._source(drawing)
        curve = src.file_curve(curve)
        if curve in src.order:
            self.set_order(drawing, [c for c in src.order if c != curve])

    def use(self, drawing: int, curve: int, position: int | None = None) -> None:
        """Use a left-out file curve again, at ``position`` (default: last)."""
        src = self._source(drawing)
        curve = src.file_curve(curve)
        if curve in src.order:
            return
        order = list(src.order)
        position = len(order) if position is None else position
        if not is_int(position) or not 0 <= position <= len(order):
            raise IndexError(f"{quoted(src.name)}: position {position!r} is out of range (0..{len(order)})")
        order.insert(int(position), curve)
        self.set_order(drawing, order)

    def flip(self, drawing: int, curve: int, flipped: bool | None = None) -> None:
        """Travel file curve ``curve`` the other way (``flipped=None`` toggles)."""
        src = self._source(drawing)
        curve = src.file_curve(curve)
        new = (not src.flipped[curve]) if flipped is None else bool(flipped)
        if new != src.flipped[curve]:
            src.flipped[curve] = new
            self._changed(arrangement=True)

    def set_start(self, drawing: int, curve: int, point: int) -> None:
        """Start closed file curve ``curve`` at its point ``point`` (an index into the file curve)."""
        src = self._source(drawing)
        curve = src.file_curve(curve)
        n = len(src.drawing.curves[curve])
        if not src.drawing.closed[curve]:
            raise ValueError(
                f"{quoted(src.name)}: file curve {curve} is open; only a closed curve has a start "
                "to choose (flip an open curve to swap its ends)"
            )
        if not is_int(point) or not 0 <= point < n:
            raise IndexError(f"{quoted(src.name)}: point {point!r} is out of range (file curve {curve} has {n} points)")
        if src.start[curve] != point:
            src.start[curve] = int(point)
            self._changed(arrangement=True)

    def mark_matched(
        self, drawing: int, curve: int, output: int | None, flipped: bool | None = None, start: int | None = None
    ) -> None:
        """Remember that Match automatically set file curve ``curve``'s direction and start (``flipped``,
        ``start``; default: as they are now), as output curve ``output`` (None forgets it): while both
        stay so, no orientation note contradicts the match."""
        src = self._source(drawing)
        curve = src.file_curve(curve)
        before = src.matched.get(curve)
        if output is None:
            src.matched.pop(curve, None)
        else:
            flipped = src.flipped[curve] if flipped is None else bool(flipped)
            src.matched[curve] = (int(output), flipped, src.start[curve] if start is None else int(start))
        if src.matched.get(curve) != before:
            self._changed()

    def arranged(self, drawing: int) -> Drawing:
        """The drawing with its curves in order, flipped and started as set (before registration)."""
        return self._source(drawing).arranged()

    def arranged_drawings(self) -> list[Drawing]:
        """Every drawing with its curves in the chosen order, flips and starts applied."""
        return [self.arranged(k) for k in range(len(self._sources))]

    def point_of(self, drawing: int, position: int, entry) -> np.ndarray:
        """Where an entry (point index or arc fraction) is on an arranged curve: an (x, y) array."""
        return self._source(drawing).point_on(position, entry)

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
                for p, (reverse, _, _) in enumerate(orientation(self._sources[0], src)):
                    if reverse:
                        self.flip(k, src.order[p])
                for p, (_, nearest, _) in enumerate(orientation(self._sources[0], src)):
                    if nearest is not None:
                        self.set_start(k, src.order[p], nearest)

    # ------------------------------------------------------------------ points per curve
    @property
    def points_per_curve(self):
        """Points per curve after registration: None (the most any drawing has), an int, or one int per curve."""
        return self._ppc

    @points_per_curve.setter
    def points_per_curve(self, value):
        new = check_points_per_curve(value)
        if new != self._ppc:
            self._ppc = new
            self._changed()

    # ------------------------------------------------------------------ report and registration
    def report(self) -> Report:
        """What does not match, in plain words, next to the drawing it concerns.

        Includes why registration fails (anchors out of order, too few points, ...) once the
        curves themselves match.
        """
        rep = check_sources(self._sources, self._anchors, self._ppc)
        if rep.ok and self._sources:
            error = self.preview().error
            if error:
                rep.general.append(Issue("error", error))
        return rep

    def preview(self) -> Preview:
        """Registered drawings and the anchors' point indices, or the reason registration is not possible."""
        if self._preview is not None and self._preview[0] == self.version:
            return self._preview[1]
        result = self._register()
        self._preview = (self.version, result)
        return result

    def _register(self) -> Preview:
        rep = check_sources(self._sources, self._anchors, self._ppc)
        if rep.errors:
            return Preview(None, {}, " ".join(rep.errors))
        drawings = self.arranged_drawings()
        pairs, ids = self.register_anchors()
        try:
            out = register(drawings, points_per_curve=self._ppc, anchors=pairs or None, align_closed=False)
        except RegistrationError as e:
            return Preview(None, {}, explain_registration(str(e), [self.anchor_label(i) for i in ids], self.names))
        return Preview(out, anchor_points(self._sources, out, pairs, ids), None)

    def registered(self) -> list[Drawing]:
        """The registered drawings (same curves and point counts; anchors on common point indices).

        Raises :class:`ImportSessionError` with every problem in plain words when the drawings
        do not match yet.
        """
        p = self.preview()
        if p.drawings is None:
            raise ImportSessionError(f"cannot register the drawings: {p.error}")
        return p.drawings

    def to_family(self, **kwargs) -> Family:
        """A new :class:`sfwidgets.Family` of the registered drawings (names: the files' names).

        Keyword arguments go to ``Family`` (rendering, strategy, seed, oracle, max_level, names).
        """
        drawings = self.registered()
        if len(drawings) < 2:
            raise ImportSessionError(f"a family needs at least 2 drawings, the session has {len(drawings)}")
        kwargs.setdefault("names", [re.sub(r"\.svg$", "", n, flags=re.I) for n in self.names])
        return Family(drawings, **kwargs)

    # ------------------------------------------------------------------ plain data and file
    def to_dict(self) -> dict:
        """The whole session as JSON-ready data (files as SVG text)."""
        self._prune_steps()
        return state_dict(self._sources, self._anchors, self.tolerance, self._ppc, self._steps, self._next_anchor)

    @classmethod
    def from_dict(cls, data: dict, where: str = "import state") -> ImportSession:
        """A session from :meth:`to_dict` data; raises ImportSessionError naming the bad field."""
        session = restore_session(cls, data, where)
        session._changed()
        return session

    def save(self, path) -> Path:
        """Write the session beside a family file as ``<path>.import.json`` (atomic); returns that path."""
        return write_state(self.to_dict(), path)

    @classmethod
    def load(cls, path) -> ImportSession:
        """Read ``<path>.import.json`` (``path`` is the family file or the sidecar itself)."""
        data, target = read_state(path)
        return cls.from_dict(data, where=str(target))
