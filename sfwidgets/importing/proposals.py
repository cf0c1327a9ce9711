"""Carry out Match automatically's proposals (merge, split, drop) on an import session, then match again.

``apply_found_proposals(session, c, proposals)`` turns proposals of ``c`` (the correspondence
Match automatically gave on this session) into the session's curve edits (`curve_edits`:
saved with it, undone with ``undo_edit``) and matches again with ``match_again``. Matching
again keeps what the author did: every position whose curves no edit changed keeps its curves,
flips, starts and anchors; only the curves the edits changed, and curves newly matched in every
drawing, are arranged (and anchored) as the new correspondence says. The edits and the matching
are one undo step (``session.edit_step``): ``undo_edit`` gives back the arrangement and anchors as
they were before; ``find_again`` then lists the proposals again without changing the session.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..geometry.correspondence import Correspondence, Proposal, ProposalError, correspond
from ..geometry.correspondence.fixes import check_proposals
from .automatic import arrange_groups, file_groups, matching_inputs
from .report import quoted

__all__ = ["apply_found_proposals", "match_again", "find_again", "is_current", "touched_by"]


def is_current(session, c: Correspondence) -> bool:
    """Were ``c``'s inputs the session's curves as they are now (no edit, undo or new drawing since)?"""
    try:
        drawings, _ = matching_inputs(session)
    except Exception:  # noqa: BLE001 - an unreadable drawing: no proposal applies
        return False
    if len(drawings) != len(c.inputs):
        return False
    for d, e in zip(drawings, c.inputs):
        if d.closed != e.closed or len(d.curves) != len(e.curves):
            return False
        if not all(a.shape == b.shape and np.array_equal(a, b) for a, b in zip(d.curves, e.curves)):
            return False
    return True


def _target(p: Proposal, c: Correspondence) -> tuple[int, tuple[int, ...]]:
    """The drawing and input curves a proposal changes (a drop of reference curves: the reference)."""
    return (c.reference, p.reference_curves) if p.action == "drop" and not p.curves else (p.drawing, p.curves)


def _where(session, c: Correspondence, p: Proposal) -> str:
    k, curves = _target(p, c)
    name = session.names[k] if 0 <= k < len(session) else f"drawing {k}"
    return f"{quoted(name)}, input curve{'s' if len(curves) != 1 else ''} {', '.join(map(str, curves))}"


def _first_refused(c: Correspondence, proposals: list[Proposal]) -> Proposal:
    """The first proposal that, with the ones before it, does not pass ``check_proposals``."""
    for i, p in enumerate(proposals):
        try:
            check_proposals(c.inputs, proposals[: i + 1], c.reference)
        except ProposalError:
            return p
    return proposals[0]


def apply_found_proposals(session, c: Correspondence, proposals: Sequence[Proposal]) -> Correspondence:
    """Carry out ``proposals`` (of ``c.proposals``) as curve edits of ``session`` and match again.

    ``c`` must be the correspondence Match automatically found on the session as it is now: a
    proposal of another result, or of a session whose curves changed since (an edit applied or
    undone, a drawing added or removed), raises ``sf.ProposalError`` naming the drawing and
    curves, and so do two proposals that change one curve. Returns the new correspondence.
    """
    proposals = list(proposals)
    if not proposals:
        raise ProposalError("no proposal to apply (Match automatically lists them)")
    for p in proposals:
        if p not in c.proposals:
            raise ProposalError(f"proposal {p!s:.120} is not one of this match's proposals; match automatically again")
    if not is_current(session, c):
        p = proposals[0]
        raise ProposalError(
            f"proposal {p.text!r} ({_where(session, c, p)}) is stale: the session's curves changed since "
            "Match automatically (an edit was applied or undone, or a drawing was added or removed); "
            "match automatically again"
        )
    try:
        check_proposals(c.inputs, proposals, c.reference)  # the same checks as Correspondence.apply
    except ProposalError as e:
        raise ProposalError(f"{_where(session, c, _first_refused(c, proposals))}: {e}") from None
    _, files = matching_inputs(session)
    now = [{f: f for f in range(len(session.source_drawing(k).curves))} for k in range(len(session))]
    touched: list[set[int]] = [set() for _ in range(len(session))]
    with session.edit_step(), session.batch():  # one undo step: the edits and the matching after them
        for p in proposals:
            k, curves = _target(p, c)
            fc = [now[k][files[k][i]] for i in curves]
            if p.action == "merge":
                moved = session.merge_curves(k, *fc)
                new = {moved[fc[0]]}
            elif p.action == "split":
                moved = session.split_curve(k, fc[0], p.at)
                new = {moved[fc[0]], moved[fc[0]] + 1}
            else:
                moved = {i: i for i in range(len(session.source_drawing(k).curves))}
                for f in fc:
                    if f not in session.dropped(k):  # one reference curve missing from several drawings
                        session.drop_curve(k, f)
                new = set(fc)
            now[k] = {old: moved[cur] for old, cur in now[k].items() if cur in moved}
            touched[k] = {moved[t] for t in touched[k] if t in moved} | new
        return match_again(session, touched, **c.options)


def find_again(session, **options) -> Correspondence:
    """What Match automatically finds on the session as it is, without changing the session (its
    proposals fit the session's curves: after an undo gave the arrangement back, they are listed again)."""
    drawings, _ = matching_inputs(session)
    return correspond(drawings, names=session.names, **options)


def touched_by(record: dict) -> set[int]:
    """The file curves an undone edit record gives back (to match again)."""
    if record["action"] == "merge":
        return set(record["curves"])
    return {record["curve"]}


def match_again(session, touched: Sequence[set[int]], **options) -> Correspondence:
    """Match the session's curves again, keeping the author's work where no edit changed the curves.

    ``touched[k]`` are the file curves of drawing k that edits changed. A position whose curve is
    untouched in every drawing keeps its curves, flips, starts and the anchors on them; the
    other positions get the new correspondence's groups that use none of the kept curves, with
    its flips, starts and anchors (anchors with a point elsewhere are replaced). Returns it.
    """
    drawings, files = matching_inputs(session)
    c = correspond(drawings, names=session.names, **options)
    n = len(drawings)
    groups = file_groups(c, files)
    orders = [session.order(k) for k in range(n)]
    m = max(len(o) for o in orders)
    settled = [p for p in range(m) if all(p < len(o) and o[p] not in touched[k] for k, o in enumerate(orders))]
    held = [{orders[k][p] for p in settled} for k in range(n)]
    fresh = [j for j, g in enumerate(groups) if not any(g[k] in held[k] for k in range(n))]
    rows: list[tuple[str, int]] = []
    queue = list(fresh)
    for p in range(m):
        if p in settled:
            rows.append(("keep", p))
        elif queue:
            rows.append(("new", queue.pop(0)))
    rows += [("new", j) for j in queue]
    with session.batch():
        for a in session.anchors:
            on = session.anchor_file_curves(a["id"])
            if any(b is not None and b not in held[k] for k, b in enumerate(on)):
                session.delete_anchor(a["id"])
        for k in range(n):
            session.set_order(k, [orders[k][i] if kind == "keep" else groups[i][k] for kind, i in rows])
        arrange_groups(session, c, files, fresh)
    return c
