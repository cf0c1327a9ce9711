"""Applying the proposals for unequal curve counts: merge two curves, split one in two, drop one.

``apply_proposals(drawings, proposals, reference)`` returns copies of the input drawings with
the proposals carried out (all at once, each naming curves by their input index), so that
``correspond`` can run again on curve counts that agree. A merge joins two open curves at
their nearest ends; a split cuts an open curve at the arc fraction the proposal gives; a drop
removes a curve (the reference's own curve when the proposal names only reference curves).
``check_proposals`` makes the same checks without building the drawings (an import session
carries the proposals out on its own file curves).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..drawing import Drawing
from ..registration import RegistrationError
from .sampling import at_fractions, vertex_fractions
from .unequal import Proposal

__all__ = ["apply_proposals", "check_proposals", "ProposalError", "join_plan", "joined", "cut"]


class ProposalError(RegistrationError):
    """A proposal cannot be applied: stale, from another correspondence, or clashing with another."""


def join_plan(first: np.ndarray, second: np.ndarray) -> tuple[bool, bool]:
    """How two open curves join at their nearest ends, the first curve's direction kept:
    (the second comes before the first, the second is travelled backwards)."""
    ends = [(first[-1], second[0], False, False), (first[-1], second[-1], False, True)]
    ends += [(first[0], second[-1], True, False), (first[0], second[0], True, True)]
    _, _, before, backwards = min(ends, key=lambda e: float(np.linalg.norm(e[0] - e[1])))
    return before, backwards


def joined(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Two open curves as one, joined as `join_plan` says (a shared end point is kept once)."""
    before, backwards = join_plan(first, second)
    other = second[::-1] if backwards else second
    head, tail = (other, first) if before else (first, other)
    if np.allclose(head[-1], tail[0]):
        tail = tail[1:]
    return np.vstack([head, tail])


def cut(points: np.ndarray, at: float) -> tuple[np.ndarray, np.ndarray]:
    """An open curve cut at arc fraction ``at``: the two parts share the cut point."""
    t = vertex_fractions(points, False)
    point = at_fractions(points, False, np.array([at]))
    before, after = points[t < at], points[t > at]
    return np.vstack([before, point]), np.vstack([point, after])


def check_proposals(
    drawings: Sequence[Drawing], proposals: Sequence[Proposal], reference: int
) -> dict[int, dict[int, tuple]]:
    """The edits ``proposals`` make (drawing -> input curve -> edit), checked without carrying them out:
    raises ProposalError for a curve a drawing does not have, two proposals changing one curve, a
    merge or split of a closed curve, or a drawing left without curves."""
    edits: dict[int, dict[int, tuple]] = {}  # drawing -> input curve -> edit
    dropped: set[tuple[int, int]] = set()
    for p in proposals:
        if not isinstance(p, Proposal):
            raise ProposalError(f"a proposal must be a Proposal from Correspondence.proposals, got {type(p).__name__}")
        k, curves = (reference, p.reference_curves) if p.action == "drop" and not p.curves else (p.drawing, p.curves)
        if not 0 <= k < len(drawings) or any(not 0 <= c < len(drawings[k].curves) for c in curves):
            raise ProposalError(f"proposal {p.text!r} names curves that drawing {k} does not have")
        if p.action == "drop" and all((k, c) in dropped for c in curves):
            continue  # the same reference curve missing from several drawings: one drop
        for c in curves:
            if c in edits.setdefault(k, {}):
                raise ProposalError(f"two proposals change curve {c} of drawing {k}: apply one, then match again")
        if p.action == "merge":
            keep, gone = curves
            if drawings[k].closed[keep] or drawings[k].closed[gone]:
                raise ProposalError(f"proposal {p.text!r}: only open curves can be merged")
            edits[k][keep], edits[k][gone] = ("merge", gone), ("gone",)
        elif p.action == "split":
            if p.at is None or drawings[k].closed[curves[0]]:
                raise ProposalError(f"proposal {p.text!r}: only an open curve with a cut point can be split")
            edits[k][curves[0]] = ("split", p.at)
        elif p.action == "drop":
            for c in curves:
                edits[k][c] = ("gone",)
                dropped.add((k, c))
        else:
            raise ProposalError(f"unknown proposal action {p.action!r}; accepted: merge, split, drop")
    for k, d in enumerate(drawings):
        if [e[0] for e in edits.get(k, {}).values()].count("gone") == len(d.curves):  # a split curve stays
            raise ProposalError(f"the proposals would leave drawing {k} without curves")
    return edits


def apply_proposals(drawings: Sequence[Drawing], proposals: Sequence[Proposal], reference: int) -> list[Drawing]:
    """The drawings with every proposal applied (see the module docstring); the inputs are not changed."""
    edits = check_proposals(drawings, proposals, reference)
    out = []
    for k, d in enumerate(drawings):
        kept: list[np.ndarray] = []
        closed: list[bool] = []
        style: list[dict] = []
        for c, (pts, cl, st) in enumerate(zip(d.curves, d.closed, d.style)):
            edit = edits.get(k, {}).get(c)
            if edit is None:
                parts = [pts]
            elif edit[0] == "gone":
                parts = []
            elif edit[0] == "merge":
                parts = [joined(pts, d.curves[edit[1]])]
            else:
                parts = list(cut(pts, edit[1]))
            kept += parts
            closed += [cl] * len(parts)
            style += [st] * len(parts)
        out.append(Drawing(kept, closed=closed, style=style))
    return out
