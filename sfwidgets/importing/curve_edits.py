"""Edits of a drawing's file curves in an import session: merge two, split one, drop one; undone last first.

An edit is kept as a JSON-ready record in its source's ``edits`` (saved with the session). The
curves as read are never changed: `replay` rebuilds the edited file curves from them, so a saved
session reopens to the same curves. The join and the cut are
:mod:`sfwidgets.geometry.correspondence.fixes`'s (``joined``, ``cut``), so an edit here gives the
curves ``Correspondence.apply`` gives. A drop leaves the curve out (and out of Match
automatically's input) without changing any curve.

Each merge or split carries the drawing's arrangement and anchors along (a `Remap`): curves
after it change index, the merged curve (or the first part of a split one) keeps its place in
the order and its direction, the second part of a split curve is left out until it is matched,
and every anchor stays on the same point of the drawing.

Every edit is made inside an undo step (`edit_step`, from `undo_steps`): undoing it puts back the
copy of the arrangement and anchors the step took first, exactly; only when the session's curves
changed since (another drawing edited, added or removed) is the edit undone by its `Remap` back.
"""

from __future__ import annotations

import contextlib
import copy
import math
from dataclasses import dataclass

import numpy as np

from ..checks import is_int
from ..geometry.correspondence.fixes import cut, join_plan, joined
from ..geometry.correspondence.sampling import vertex_fractions
from ..geometry.drawing import Drawing
from .anchors import Anchor, anchor_views
from .report import edit_text, plural, quoted, undo_text  # noqa: F401 - the edit words, importable here as before
from .sources import Source, dropped_curves, kept_curves  # noqa: F401 - kept_curves importable here as before
from .undo_steps import Step, check_anchor_ids, fits, read_step, start_step

__all__ = [
    "ACTIONS",
    "CurveEdits",
    "check_record",
    "edit_text",
    "undo_text",
    "edited",
    "kept_curves",
    "remap_for",
    "replay",
    "apply_remap",
]

ACTIONS = ("merge", "split", "drop")


def _curve(d: Drawing, c, name: str, what: str) -> int:
    n = len(d.curves)
    if not is_int(c) or not 0 <= c < n:
        raise IndexError(f"{quoted(name)}: {what} {c!r} is out of range (it has {plural(n, 'curve')}, 0..{n - 1})")
    return int(c)


def _open(d: Drawing, c: int, name: str, verb: str) -> None:
    if d.closed[c]:
        raise ValueError(f"{quoted(name)}: file curve {c} is closed; only open curves can be {verb}")


def check_record(d: Drawing, dropped: set, record, name: str) -> dict:
    """An edit record checked against drawing ``d`` (its file curves before the edit); returns a clean copy."""
    if not isinstance(record, dict) or record.get("action") not in ACTIONS:
        got = record.get("action") if isinstance(record, dict) else record
        raise ValueError(f"{quoted(name)}: unknown edit {got!r}; accepted: {', '.join(ACTIONS)}")
    action = record["action"]
    if action == "merge":
        curves = record.get("curves")
        if not isinstance(curves, (list, tuple)) or len(curves) != 2:
            raise ValueError(f"{quoted(name)}: a merge names two file curves, got {curves!r}")
        a, b = (_curve(d, c, name, "file curve") for c in curves)
        if a == b:
            raise ValueError(f"{quoted(name)}: cannot merge file curve {a} with itself")
        for c in (a, b):
            _open(d, c, name, "merged")
        out = {"action": action, "curves": [a, b]}
        out["first_flipped"] = bool(record.get("first_flipped", False))
        out["second_flipped"] = bool(record.get("second_flipped", False))
        out["second_position"] = _position(record.get("second_position"), name)
        touched = (a, b)
    elif action == "split":
        c = _curve(d, record.get("curve"), name, "file curve")
        _open(d, c, name, "split")
        at = record.get("at")
        if not isinstance(at, (int, float)) or isinstance(at, bool) or not (math.isfinite(at) and 0.0 < at < 1.0):
            raise ValueError(f"{quoted(name)}: split of file curve {c}: at={at!r} must be an arc fraction in (0, 1)")
        out, touched = {"action": action, "curve": c, "at": float(at)}, (c,)
    else:
        c = _curve(d, record.get("curve"), name, "file curve")
        out, touched = {"action": action, "curve": c, "position": _position(record.get("position"), name)}, (c,)
    gone = [c for c in touched if c in dropped]
    if gone:
        raise ValueError(f"{quoted(name)}: file curve {gone[0]} was dropped; undo that drop before editing it")
    return out


def _position(p, name: str):
    if p is None or (is_int(p) and p >= 0):
        return None if p is None else int(p)
    raise ValueError(f"{quoted(name)}: a saved position must be a non-negative int or null, got {p!r}")


def edited(d: Drawing, record: dict) -> Drawing:
    """Drawing ``d`` with one checked edit carried out (the same curves as ``fixes.apply_proposals`` makes)."""
    curves, closed, style = list(d.curves), list(d.closed), list(d.style)
    if record["action"] == "merge":
        a, b = record["curves"]
        curves[a] = joined(curves[a], curves[b])
        for lst in (curves, closed, style):
            del lst[b]
    elif record["action"] == "split":
        c = record["curve"]
        curves[c : c + 1] = list(cut(curves[c], record["at"]))
        closed.insert(c, False)
        style.insert(c, style[c])
    return Drawing(curves, closed=closed, style=style)


def replay(original: Drawing, records, name: str) -> tuple[Drawing, set[int], list[dict]]:
    """The file curves after every edit in turn, the dropped ones, and the checked records."""
    if not isinstance(records, list):
        raise ValueError(f"{quoted(name)}: edits should be a list, got {type(records).__name__}")
    d, clean = original, []
    for i, r in enumerate(records):
        try:
            r = check_record(d, dropped_curves(len(original.curves), clean), r, name)
        except (ValueError, IndexError) as e:
            raise type(e)(f"edit {i + 1}: {e}") from None
        d = edited(d, r)
        clean.append(r)
    return d, dropped_curves(len(original.curves), clean), clean


@dataclass
class Remap:
    """How one edit (or its undo) moves file curves: ``kept`` the untouched ones (old -> new index);
    ``pieces`` (old curve, old from, old to, new curve, new from, new to) the arc fractions of the
    changed ones; ``heirs`` the new curve that takes a changed curve's place in the order;
    ``flips`` the changed curves' new directions; ``insert`` (new curve, position) one to use again."""

    kept: dict[int, int]
    pieces: list[tuple[int, float, float, int, float, float]]
    heirs: dict[int, int]
    flips: dict[int, bool]
    insert: tuple[int, int] | None = None


def _merge_pieces(before: Drawing, after: Drawing, a: int, b: int) -> list[tuple]:
    """The pieces of a merge of a and b: where each curve's arc lies on the joined curve."""
    first, second = before.curves[a], before.curves[b]
    second_first, backwards = join_plan(first, second)
    new = a - (b < a)
    frac = vertex_fractions(after.curves[new], False)
    n_head = len(second) if second_first else len(first)
    shared = len(after.curves[new]) == len(first) + len(second) - 1
    head_end, tail_start = frac[n_head - 1], frac[n_head - 1 if shared else n_head]
    s_from, s_to = (1.0, 0.0) if backwards else (0.0, 1.0)
    if second_first:
        return [(b, s_from, s_to, new, 0.0, head_end), (a, 0.0, 1.0, new, tail_start, 1.0)]
    return [(a, 0.0, 1.0, new, 0.0, head_end), (b, s_from, s_to, new, tail_start, 1.0)]


def remap_for(src: Source, before: Drawing, after: Drawing, record: dict, undo: bool = False) -> Remap:
    """The `Remap` of a checked merge or split record from ``before`` to ``after`` (``undo``: back again,
    then ``before`` is the edited drawing and ``after`` the one the edit was made on)."""
    flipped = src.flipped
    if record["action"] == "merge":
        a, b = record["curves"]
        new = a - (b < a)
        if not undo:
            kept = kept_curves(len(before.curves), record)
            return Remap(kept, _merge_pieces(before, after, a, b), {a: new, b: new}, {new: flipped[a]})
        kept = {v: k for k, v in kept_curves(len(after.curves), record).items()}
        pieces = [(n, nf, nt, o, of, ot) for o, of, ot, n, nf, nt in _merge_pieces(after, before, a, b)]
        turned = flipped[new] != record["first_flipped"]  # the merged curve was flipped since
        flips = {a: flipped[new], b: record["second_flipped"] != turned}
        position = record["second_position"]
        return Remap(kept, pieces, {new: a}, flips, None if position is None else (b, position))
    c = record["curve"]
    at = record["at"]
    if not undo:
        pieces = [(c, 0.0, at, c, 0.0, 1.0), (c, at, 1.0, c + 1, 0.0, 1.0)]
        return Remap(kept_curves(len(before.curves), record), pieces, {c: c}, {c: flipped[c], c + 1: flipped[c]})
    kept = {v: k for k, v in kept_curves(len(after.curves), record).items()}
    pieces = [(c, 0.0, 1.0, c, 0.0, at), (c + 1, 0.0, 1.0, c, at, 1.0)]
    return Remap(kept, pieces, {c: c, c + 1: c}, {c: flipped[c]})


def _moved_entry(remap: Remap, before: Drawing, after: Drawing, c: int, entry):
    """(new file curve, entry) of a point on old file curve ``c``: the same point of the drawing."""
    if c in remap.kept:
        return remap.kept[c], entry
    f = float(vertex_fractions(before.curves[c], False)[entry]) if is_int(entry) else float(entry)
    mine = [p for p in remap.pieces if p[0] == c]

    def miss(p):  # 0 inside the piece, else how far outside
        lo, hi = min(p[1], p[2]), max(p[1], p[2])
        return max(lo - f, 0.0, f - hi)

    _, of, ot, new, nf, nt = min(mine, key=miss)
    t = 0.0 if ot == of else min(max((f - of) / (ot - of), 0.0), 1.0)
    g = nf + t * (nt - nf)
    n = len(after.curves[new])
    if is_int(entry):
        return new, int(np.argmin(np.abs(vertex_fractions(after.curves[new], False) - g)))
    return (new, n - 1) if g >= 1.0 else (new, max(g, 0.0))


def apply_remap(src: Source, anchors: list[Anchor], remap: Remap, after: Drawing) -> None:
    """Move ``src``'s order, flips, starts and its points of ``anchors`` to the curves of ``after``."""
    before = src.drawing
    order: list[int] = []
    for c in src.order:
        new = remap.kept.get(c, remap.heirs.get(c))
        if new is not None and new not in order:
            order.append(new)
    if remap.insert is not None and remap.insert[0] not in order:
        order.insert(min(remap.insert[1], len(order)), remap.insert[0])
    n = len(after.curves)
    flipped, start = [False] * n, [0] * n
    for old, new in remap.kept.items():
        flipped[new], start[new] = src.flipped[old], src.start[old]
    for new, f in remap.flips.items():
        flipped[new] = bool(f)
    for a in anchors:
        if src.uid in a.at:
            a.at[src.uid] = _moved_entry(remap, before, after, *a.at[src.uid])
    src.drawing, src.order, src.flipped, src.start = after, order, flipped, start
    src.matched = {remap.kept[c]: m for c, m in src.matched.items() if c in remap.kept}


class CurveEdits:
    """Merge, split and drop file curves of an ImportSession's drawings; saved with it, undone last first.

    A mixin over the session's ``_sources``, ``_anchors``, ``_next_anchor``, ``_steps``, ``_step``,
    ``_source(k)``, ``leave_out`` and ``_changed()`` (set up by ``session.ImportSession``). Each
    method returns where every file curve of the drawing went (old index -> new index), so that
    several edits named by the old indices can be made one after the other.
    """

    _sources: list[Source]
    _anchors: list[Anchor]
    _next_anchor: int
    _steps: list[Step]  # undo steps, oldest first (see `undo_steps`)
    _step: Step | None  # the step being made

    def merge_curves(self, drawing: int, first: int, second: int) -> dict[int, int]:
        """Join open file curves ``first`` and ``second`` at their nearest ends, ``first``'s direction kept.

        The merged curve is file curve ``first`` (one less when ``second`` came before it), in
        the place in the order of whichever of the two comes first there; the curves after
        ``second`` move down one; anchors on either stay on their points.
        """
        return self._edit(drawing, {"action": "merge", "curves": [first, second]})

    def split_curve(self, drawing: int, curve: int, at: float) -> dict[int, int]:
        """Cut open file curve ``curve`` at arc fraction ``at`` in (0, 1) into two curves sharing the cut point.

        The first part keeps the curve's index, place and direction; the second becomes file
        curve ``curve + 1`` (left out until it is placed or matched) and the curves after it
        move up one.
        """
        return self._edit(drawing, {"action": "split", "curve": curve, "at": at})

    def drop_curve(self, drawing: int, curve: int) -> dict[int, int]:
        """Leave file curve ``curve`` out (as `leave_out`) and out of Match automatically's input."""
        return self._edit(drawing, {"action": "drop", "curve": curve})

    def curve_edits(self, drawing: int) -> list[dict]:
        """The drawing's edits in the order they were made (records as saved; `edit_text` puts one in words)."""
        return [dict(r) for r in self._source(drawing).edits]

    def dropped(self, drawing: int) -> list[int]:
        """The drawing's dropped file curves."""
        return sorted(self._source(drawing).dropped)

    def undo_edit(self, drawing: int) -> dict:
        """Undo the drawing's last edit; returns its record, with ``restored``, ``undone`` and ``anchors_removed``.

        The curves come back as they were. When the session's curves are still the ones the edit's
        step left (no drawing added, removed or edited since), the whole step is undone
        (``restored`` True): every edit made with it (Apply all's, in every drawing; ``undone`` lists
        them as [drawing, record], last first), and the arrangement and anchors come back exactly as
        they were before it (ids and list order too). Changes of the arrangement made since are
        undone with it; anchors placed since are moved back along the curves and kept while their
        points sit on one curve in every drawing, the others are removed (``anchors_removed``: the
        numbers they were shown with). Otherwise (``restored`` False) only this edit is undone and
        the arrangement and anchors are moved back onto its curves (a curve that was in use before a
        merge or drop is used again at its old place).
        """
        src = self._source(drawing)
        if not src.edits:
            raise ValueError(f"{quoted(src.name)} has no curve edits to undo")
        step = self._step_of(src)
        if step is not None:
            out = self._undo_step(step, src)
        else:
            record = self._undo_one(src)
            out = dict(record, restored=False, undone=[[int(drawing), dict(record)]], anchors_removed=[])
        self._prune_steps()
        self._changed(arrangement=True)
        return out

    def undone_with(self, drawing: int) -> list[int]:
        """The other drawings whose edits `undo_edit` of ``drawing`` takes back too (made by the same step)."""
        src = self._source(drawing)
        step = self._step_of(src)
        edited = set() if step is None else set(step.edited())
        return [k for k, s in enumerate(self._sources) if s is not src and s.uid in edited]

    def _step_of(self, src: Source) -> Step | None:
        """The step that made ``src``'s last edit, when it can still be undone exactly."""
        n = len(src.edits)
        mine = [s for s in self._steps if s.made.get(src.uid) == n and s.counts.get(src.uid, n) < n]
        return mine[-1] if n and mine and fits(mine[-1], self._sources) else None

    def _undo_one(self, src: Source) -> dict:
        record = src.edits[-1]
        if record["action"] == "drop":
            c = record["curve"]
            if record["position"] is not None and c not in src.order:
                src.order.insert(min(record["position"], len(src.order)), c)
        else:
            before, _, _ = replay(src.original, src.edits[:-1], src.name)
            apply_remap(src, self._anchors, remap_for(src, src.drawing, before, record, undo=True), before)
        src.edits.pop()
        return dict(record)

    def _undo_step(self, step: Step, asked: Source) -> dict:
        """Undo every edit of ``step`` and put its copy of the arrangement and anchors back."""
        labels = {a.id: i + 1 for i, a in enumerate(self._anchors)}
        later = [a for a in self._anchors if a.id >= step.end_id]
        undone = []
        for k, src in enumerate(self._sources):
            count = step.counts[src.uid]
            if len(src.edits) > count:
                while len(src.edits) > count:  # last first, carrying the later anchors back along the curves
                    record = src.edits[-1]
                    if record["action"] != "drop":
                        before, _, _ = replay(src.original, src.edits[:-1], src.name)
                        apply_remap(src, later, remap_for(src, src.drawing, before, record, undo=True), before)
                    undone.append([k, dict(src.edits.pop())])
                src.drawing, _, _ = replay(src.original, src.edits, src.name)
            src.order, src.flipped, src.start, src.matched = copy.deepcopy(step.arrangement[src.uid])
        views = anchor_views(later, self._sources)
        fit = [v["curve"] is not None and all(e is not None for e in v["points"]) for v in views]
        self._anchors = [Anchor(a.id, dict(a.at)) for a in step.anchors] + [a for a, ok in zip(later, fit) if ok]
        self._steps.remove(step)
        record = next(r for k, r in undone if self._sources[k] is asked)
        removed = [labels[a.id] for a, ok in zip(later, fit) if not ok]
        return dict(record, restored=True, undone=undone, anchors_removed=removed)

    def _prune_steps(self) -> None:
        """Forget the steps that can no longer be undone exactly (their edits were taken back, or a drawing
        they knew was removed)."""
        uids = tuple(s.uid for s in self._sources)
        count = {s.uid: len(s.edits) for s in self._sources}
        self._steps = [s for s in self._steps if s.uids == uids and all(s.made[u] <= count[u] for u in uids)]

    @contextlib.contextmanager
    def edit_step(self):
        """Make the curve edits inside (and whatever follows them: Apply matches again) one undo step.

        Undoing any of its edits with `undo_edit` undoes them all and gives back the arrangement and
        anchors as they were when the step began. Steps do not nest: an inner one joins the outer.
        """
        if self._step is not None:
            yield
            return
        step = start_step(self._sources, self._anchors)
        self._step = step
        try:
            yield
        finally:
            self._step = None
            step.made = {s.uid: len(s.edits) for s in self._sources}
            step.end_id = self._next_anchor
            if tuple(s.uid for s in self._sources) == step.uids and step.edited():
                self._steps.append(step)

    def restore_undo_steps(self, anchor_ids, next_anchor, steps) -> None:
        """Give the anchors their saved ids and read the saved undo steps (after the anchors are restored);
        a bad field raises ValueError naming it (``anchor_ids``, ``next_anchor``, ``undo[i]...``)."""
        ids = check_anchor_ids(anchor_ids, len(self._anchors))
        if not (is_int(next_anchor) and next_anchor >= 0):
            raise ValueError(f"next_anchor should be a non-negative int, got {next_anchor!r}")
        if not isinstance(steps, list):
            raise ValueError(f"undo should be a list of steps, got {type(steps).__name__}")
        for a, i in zip(self._anchors, ids):
            a.id = i
        srcs = self._sources

        def drawing_after(k: int, n: int) -> Drawing:
            return replay(srcs[k].original, srcs[k].edits[:n], srcs[k].name)[0]

        self._steps = [read_step(d, srcs, drawing_after, f"undo[{i}]") for i, d in enumerate(steps)]
        self._next_anchor = max([int(next_anchor), *(i + 1 for i in ids), *(s.end_id for s in self._steps)])
        self._prune_steps()
        self._changed()

    def restore_edits(self, drawing: int, records) -> None:
        """Carry out saved edit records on the drawing as read (before its arrangement and anchors are restored)."""
        src = self._source(drawing)
        src.drawing, _, src.edits = replay(src.original, records, src.name)
        src.reset_arrangement()
        self._changed(arrangement=True)

    def _edit(self, drawing: int, record: dict) -> dict[int, int]:
        with self.edit_step():
            return self._edit_now(drawing, record)

    def _edit_now(self, drawing: int, record: dict) -> dict[int, int]:
        src = self._source(drawing)
        rec = check_record(src.drawing, src.dropped, record, src.name)
        n = len(src.drawing.curves)
        if rec["action"] == "drop":
            c = rec["curve"]
            rec["position"] = src.order.index(c) if c in src.order else None
            self.leave_out(drawing, c)
            src.edits.append(rec)
            self._changed(arrangement=True)
            return {i: i for i in range(n)}
        if rec["action"] == "merge":
            a, b = rec["curves"]
            rec.update(first_flipped=src.flipped[a], second_flipped=src.flipped[b])
            rec["second_position"] = src.order.index(b) if b in src.order else None
        after = edited(src.drawing, rec)
        remap = remap_for(src, src.drawing, after, rec)
        apply_remap(src, self._anchors, remap, after)
        src.edits.append(rec)
        self._changed(arrangement=True)
        return {**remap.kept, **remap.heirs}
