"""Drawings with unequal curve counts: name the curves left over and propose a merge, split or drop.

A curve left over in drawing k that continues a matched curve (their ends meet) and together
with it comes closer to the length of the reference's curve is proposed for a merge; a reference
curve with no partner in drawing k that continues a neighbour whose partner is as long as the
two together is proposed as a split of that partner; anything else is proposed for dropping.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .assignment import CurveSet, PairMatch

__all__ = ["Proposal", "propose"]

TOUCH = 0.05  # ends closer than this (in units of the drawing's spread) meet


@dataclass(frozen=True)
class Proposal:
    """A fix for unequal curve counts: ``action`` is "merge", "split" or "drop"."""

    action: str
    drawing: int  # the drawing the fix applies to
    curves: tuple[int, ...]  # its input curves concerned
    reference_curves: tuple[int, ...]  # the reference's curves concerned
    text: str
    at: float | None = None  # split: the arc fraction along the input curve where it is cut

    def __str__(self) -> str:
        return self.text


def _size_gap(a: float, b: float) -> float:
    """How far apart two curve lengths (shares of their drawings' total) are, as |log(a / b)|."""
    return float(abs(np.log(max(a, 1e-12) / max(b, 1e-12))))


def _ends(s: CurveSet, c: int) -> np.ndarray:
    return s.samples[c][[0, -1]]


def _touching(s: CurveSet, c: int, candidates) -> list[int]:
    """Open curves among ``candidates`` whose ends meet an end of open curve c."""
    if s.closed[c]:
        return []
    out = []
    for o in candidates:
        if o != c and not s.closed[o]:
            gap = np.linalg.norm(_ends(s, c)[:, None] - _ends(s, o)[None], axis=2).min()
            if gap < TOUCH:
                out.append(int(o))
    return out


def _cut_fraction(ref: CurveSet, nj: int, j: int, flip: bool) -> float:
    """Where to cut the partner of reference curve nj so that its parts match nj and j (which continues nj).

    By length: nj's share of the two, counted from the end of the partner that matches nj's
    free end (the one away from j).
    """
    share = ref.lengths[nj] / (ref.lengths[nj] + ref.lengths[j])
    gaps = np.linalg.norm(_ends(ref, nj)[:, None] - _ends(ref, j)[None], axis=2).min(axis=1)
    at = share if gaps[1] <= gaps[0] else 1.0 - share  # j continues nj's end, or comes before its start
    return float(1.0 - at if flip else at)


def _best_join(options):
    """Of (gap alone, gap joined, pair) options, the pair whose joined gap is smallest among those
    that joining brings closer than leaving alone (the first on a tie); None if joining helps none."""
    better = [(joined, pair) for alone, joined, pair in options if joined < alone]
    return min(better, key=lambda t: t[0])[1] if better else None


def propose(ref: CurveSet, other: CurveSet, match: PairMatch, k: int, name_k: str, name_ref: str) -> list[Proposal]:
    """Proposals for drawing k's curves left over and the reference's curves without a partner in k."""
    partner_of = {int(p): j for j, p in enumerate(match.partner) if p >= 0}
    out: list[Proposal] = []
    for e in match.leftover:
        best = _best_join(
            (
                _size_gap(ref.lengths[partner_of[nb]], other.lengths[nb]),
                _size_gap(ref.lengths[partner_of[nb]], other.lengths[nb] + other.lengths[e]),
                (nb, partner_of[nb]),
            )
            for nb in _touching(other, e, partner_of)
        )
        if best is not None:
            nb, j = best
            out.append(
                Proposal(
                    "merge",
                    k,
                    (nb, e),
                    (j,),
                    f"{name_k}: input curves {nb} and {e} meet end to end and together match "
                    f"{name_ref}'s curve {j}: merge them",
                )
            )
        else:
            out.append(
                Proposal(
                    "drop",
                    k,
                    (e,),
                    (),
                    f"{name_k}: input curve {e} has no partner in {name_ref}: drop it (an extra stroke)",
                )
            )
    for j in np.nonzero(match.partner < 0)[0].tolist():
        best = _best_join(
            (
                _size_gap(ref.lengths[nj], other.lengths[int(match.partner[nj])]),
                _size_gap(ref.lengths[nj] + ref.lengths[j], other.lengths[int(match.partner[nj])]),
                (int(match.partner[nj]), nj),
            )
            for nj in _touching(ref, j, [i for i in range(len(ref.samples)) if match.partner[i] >= 0])
        )
        if best is not None:
            nb, nj = best
            out.append(
                Proposal(
                    "split",
                    k,
                    (nb,),
                    (nj, j),
                    f"{name_k}: input curve {nb} covers {name_ref}'s curves {nj} and {j}: "
                    f"split it in two (or merge those curves of {name_ref})",
                    _cut_fraction(ref, nj, j, bool(match.flip[nj])),
                )
            )
        else:
            out.append(
                Proposal(
                    "drop",
                    k,
                    (),
                    (j,),
                    f"{name_ref}'s curve {j} has no partner in {name_k}: it is left out of the result",
                )
            )
    return out
