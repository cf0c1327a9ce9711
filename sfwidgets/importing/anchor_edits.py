"""The anchor methods of ImportSession: add, restore, move, delete and list anchors.

A mixin over the session's state: ``_sources`` (the drawings), ``_source(k)`` (a drawing by
index), ``_anchors`` and ``_next_anchor`` (the anchors and the next id) and ``_changed()``
(bump the session's version), all set up by ``session.ImportSession``.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..checks import is_int
from .anchors import Anchor, anchor_views, usable_anchors
from .report import ImportSessionError, plural, quoted
from .sources import Source

__all__ = ["AnchorEdits"]


class AnchorEdits:
    """Anchors of an ImportSession: points that must correspond across the drawings."""

    _sources: list[Source]
    _anchors: list[Anchor]
    _next_anchor: int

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
            raise ValueError(
                f"add_anchor: {len(points)} points for {plural(len(srcs), 'drawing')} (one point per drawing)"
            )
        at = {}
        for src, entry in zip(srcs, points):
            if not is_int(curve) or not 0 <= curve < len(src.order):
                raise IndexError(
                    f"add_anchor: curve {curve!r} is out of range ({quoted(src.name)} has "
                    f"{plural(len(src.order), 'curve')} in use)"
                )
            c = src.order[curve]
            entry = src.check_entry(curve, c, entry, f"add_anchor, {quoted(src.name)}")
            at[src.uid] = (c, src.from_arranged(c, entry))
        return self._add_anchor(at)

    def restore_anchor(self, entries: Sequence, where: str = "restore_anchor") -> int:
        """Add an anchor as it is saved: per drawing None or ``[file curve, entry along the file curve]``.

        Entries of drawings that could not be read are skipped; returns the anchor's id.
        """
        entries = list(entries)
        if len(entries) != len(self._sources):
            raise ValueError(f"{where}: {len(entries)} entries for {plural(len(self._sources), 'drawing')}")
        at = {}
        for src, entry in zip(self._sources, entries):
            if entry is None or src.drawing is None:
                continue
            ok = isinstance(entry, list) and len(entry) == 2 and is_int(entry[0])
            if not ok or not 0 <= entry[0] < len(src.drawing.curves):
                raise ValueError(f"{where}: bad entry {entry!r} for {quoted(src.name)} (expected [file curve, point])")
            c = int(entry[0])
            position = src.order.index(c) if c in src.order else c
            at[src.uid] = (c, src.check_entry(position, c, entry[1], where))
        return self._add_anchor(at)

    def _add_anchor(self, at: dict) -> int:
        anchor = Anchor(id=self._next_anchor, at=at)
        self._next_anchor += 1
        self._anchors.append(anchor)
        self._changed()
        return anchor.id

    def _anchor(self, anchor_id) -> Anchor:
        for a in self._anchors:
            if a.id == anchor_id and is_int(anchor_id):
                return a
        raise KeyError(f"there is no anchor with id {anchor_id!r} (ids: {[a.id for a in self._anchors]})")

    def move_anchor(self, anchor_id: int, drawing: int, point) -> None:
        """Move an anchor's point in one drawing along its curve (an arranged index or arc fraction)."""
        a = self._anchor(anchor_id)
        src = self._source(drawing)
        if src.uid not in a.at:
            raise ImportSessionError(
                f"anchor {self.anchor_label(anchor_id)} has no point in {quoted(src.name)} to move"
            )
        c = a.at[src.uid][0]
        if c not in src.order:
            raise ImportSessionError(
                f"anchor {self.anchor_label(anchor_id)} is on a curve that is left out of {quoted(src.name)}"
            )
        entry = src.check_entry(src.order.index(c), c, point, f"move_anchor, {quoted(src.name)}")
        new = (c, src.from_arranged(c, entry))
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

    def anchor_file_curves(self, anchor_id) -> list[int | None]:
        """Per drawing, the file curve an anchor's point is on (None where it has no point)."""
        a = self._anchor(anchor_id)
        return [a.at[s.uid][0] if s.uid in a.at else None for s in self._sources]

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
        return anchor_views(self._anchors, self._sources)

    def register_anchors(self) -> tuple[list, list[int]]:
        """The usable anchors in :func:`sfwidgets.register`'s format, and their ids."""
        return usable_anchors(self.anchors)
