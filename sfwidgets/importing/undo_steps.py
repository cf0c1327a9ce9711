"""Undo steps of an import session: the state a curve edit (and the matching after it) started from.

Every merge, split or drop is made inside a `Step` (``ImportSession.edit_step``; Apply and Apply all
make one step of all their edits and the matching again). When a step starts it copies the
session's arrangement (every drawing's order, flips, starts and matched curves) and its anchors
(ids, list order, points on the file curves). Undoing the step gives back the curves and this copy
exactly, as long as the curves of the session are the ones the step left (no drawing added,
removed or edited since): `fits` says so. Anchors placed after the step (ids from ``end_id`` on)
are carried back along the curves and kept while they still sit on one curve in every drawing.

A step is saved with the session (`step_json`, `read_step`) by drawing index, so undo works
after a reload too.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from ..checks import is_int
from .anchors import Anchor
from .report import quoted
from .sources import Source

__all__ = ["Step", "start_step", "fits", "step_json", "read_step", "check_anchor_ids"]


@dataclass
class Step:
    """The session as one undo step found it: per source uid its edit count (``counts``), the count it
    left (``made``), its arrangement (order, flipped, start, matched), and the anchors; ``end_id`` is the
    first anchor id the step did not make (anchors from it on were placed after the step)."""

    uids: tuple[int, ...]
    counts: dict[int, int]
    arrangement: dict[int, tuple[list[int], list[bool], list[int], dict]]
    anchors: list[Anchor]
    made: dict[int, int] = field(default_factory=dict)
    end_id: int = 0

    def edited(self) -> list[int]:
        """The uids of the drawings the step edited."""
        return [u for u in self.uids if self.made[u] > self.counts[u]]


def start_step(sources: Sequence[Source], anchors: Sequence[Anchor]) -> Step:
    """A copy of what an undo of the edits about to be made must give back."""
    return Step(
        uids=tuple(s.uid for s in sources),
        counts={s.uid: len(s.edits) for s in sources},
        arrangement={s.uid: copy.deepcopy((s.order, s.flipped, s.start, s.matched)) for s in sources},
        anchors=[Anchor(a.id, dict(a.at)) for a in anchors],
    )


def fits(step: Step, sources: Sequence[Source]) -> bool:
    """Are the session's drawings, and their edits, the ones the step left?"""
    return tuple(s.uid for s in sources) == step.uids and all(len(s.edits) == step.made[s.uid] for s in sources)


def step_json(step: Step, sources: Sequence[Source]) -> dict | None:
    """A step as JSON-ready data, by drawing index of ``sources`` (None when the drawings changed since)."""
    if tuple(s.uid for s in sources) != step.uids:
        return None
    rows = []
    for s in sources:
        order, flipped, start, matched = step.arrangement[s.uid]
        rows.append(
            {
                "edits": [step.counts[s.uid], step.made[s.uid]],
                "order": list(order),
                "flipped": list(flipped),
                "start": list(start),
                "matched": [[c, j, f, st] for c, (j, f, st) in sorted(matched.items())],
            }
        )
    anchors = [[a.id, [list(a.at[s.uid]) if s.uid in a.at else None for s in sources]] for a in step.anchors]
    return {"sources": rows, "anchors": anchors, "end_id": step.end_id}


def _fail(where: str, msg: str):
    raise ValueError(f"{where}: {msg}")


def _check_entry(d, c, e, where: str):
    if not (is_int(c) and 0 <= c < len(d.curves)):
        _fail(where, f"file curve {c!r} is out of range (0..{len(d.curves) - 1})")
    n = len(d.curves[c])
    if is_int(e) and 0 <= e < n:
        return int(c), int(e)
    if isinstance(e, float) and 0.0 <= e < 1.0:
        return int(c), e
    _fail(where, f"entry {e!r} on file curve {c} is neither a point index (0..{n - 1}) nor an arc fraction in [0, 1)")


def _read_arrangement(row: dict, d, here: str) -> tuple[list[int], list[bool], list[int], dict]:
    """A saved step's arrangement of one drawing (``d``: its curves then, None if it cannot be read), checked."""
    n = 0 if d is None else len(d.curves)
    order, flipped, start, matched = (row.get(key) for key in ("order", "flipped", "start", "matched"))
    distinct = (
        isinstance(order, list) and all(is_int(c) and 0 <= c < n for c in order) and len(set(order)) == len(order)
    )
    if not distinct:
        _fail(here, f"order should list distinct file curves 0..{n - 1}, got {order!r}")
    if not (isinstance(flipped, list) and len(flipped) == n and all(isinstance(f, bool) for f in flipped)):
        _fail(here, f"flipped should be {n} true/false values, got {flipped!r}")
    if not (isinstance(start, list) and len(start) == n and all(is_int(v) for v in start)):
        _fail(here, f"start should be {n} point indices, got {start!r}")
    for c, v in enumerate(start):
        if not (0 <= v < len(d.curves[c])) or (v and not d.closed[c]):
            _fail(here, f"start[{c}] = {v} does not fit file curve {c}")

    def entry(m) -> bool:  # [file curve, output curve, flipped, start]
        return isinstance(m, list) and len(m) == 4 and is_int(m[0]) and 0 <= m[0] < n and is_int(m[1])

    if not (isinstance(matched, list) and all(entry(m) and isinstance(m[2], bool) and is_int(m[3]) for m in matched)):
        _fail(here, f"matched should list [file curve, output curve, flipped, start] entries, got {matched!r}")
    return (
        [int(c) for c in order],
        list(flipped),
        [int(v) for v in start],
        {int(c): (int(j), bool(f), int(st)) for c, j, f, st in matched},
    )


def read_step(data, sources: Sequence[Source], drawings: Callable, where: str) -> Step:
    """A `Step` from `step_json` data; ``drawings(k, n)`` gives source k's curves after its first ``n``
    edits. Raises ValueError naming the bad field."""
    if not isinstance(data, dict) or not isinstance(data.get("sources"), list) or len(data["sources"]) != len(sources):
        _fail(where, f"should be an object with one entry per source ({len(sources)}) in 'sources'")
    step = Step(uids=tuple(s.uid for s in sources), counts={}, arrangement={}, anchors=[])
    curves = []
    for k, (s, row) in enumerate(zip(sources, data["sources"])):
        here = f"{where}, sources[{k}]"
        if not isinstance(row, dict):
            _fail(here, "should be an object")
        n_edits = row.get("edits")
        if not (isinstance(n_edits, list) and len(n_edits) == 2 and all(is_int(v) for v in n_edits)):
            _fail(here, f"edits should be [count before, count after], got {n_edits!r}")
        before, after = n_edits
        if not 0 <= before <= after <= len(s.edits):
            _fail(here, f"edits {n_edits!r} should be counts with 0 <= before <= after <= {len(s.edits)}")
        d = drawings(k, before) if s.drawing is not None else None
        curves.append(d)
        step.counts[s.uid], step.made[s.uid] = before, after
        step.arrangement[s.uid] = _read_arrangement(row, d, here)
    end_id, anchors = data.get("end_id"), data.get("anchors")
    if not (is_int(end_id) and end_id >= 0):
        _fail(where, f"end_id should be a non-negative anchor id, got {end_id!r}")
    step.end_id = int(end_id)
    if not isinstance(anchors, list):
        _fail(where, "anchors should be a list")
    for j, item in enumerate(anchors):
        here = f"{where}, anchors[{j}]"
        if not (isinstance(item, list) and len(item) == 2 and is_int(item[0]) and 0 <= item[0] < end_id):
            _fail(here, f"should be [anchor id below end_id {end_id}, entries], got {item!r}")
        if not isinstance(item[1], list) or len(item[1]) != len(sources):
            _fail(here, f"should have one entry per source ({len(sources)})")
        at = {}
        for s, d, e in zip(sources, curves, item[1]):
            if e is None or d is None:
                continue
            if not (isinstance(e, list) and len(e) == 2):
                _fail(here, f"bad entry {e!r} for {quoted(s.name)} (expected [file curve, point])")
            at[s.uid] = _check_entry(d, e[0], e[1], here)
        step.anchors.append(Anchor(int(item[0]), at))
    ids = [a.id for a in step.anchors]
    if len(set(ids)) != len(ids):
        _fail(where, f"anchor ids {ids} repeat")
    return step


def check_anchor_ids(ids, n: int) -> list[int]:
    """Saved anchor ids (``anchor_ids``): ``n`` distinct non-negative ints."""
    if not (isinstance(ids, list) and len(ids) == n and all(is_int(i) and i >= 0 for i in ids)) or len(set(ids)) != n:
        raise ValueError(f"anchor_ids should be {n} distinct non-negative ints, got {ids!r}")
    return [int(i) for i in ids]
