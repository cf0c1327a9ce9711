"""How sure :func:`correspond` is of each (drawing, curve) match, from the evidence the matching leaves.

The evidence per drawing k (other than the reference) and output curve j: the assignment's
margin (how much cheaper the chosen partner is than the next choice), its regret (how much dearer
the cheapest whole matching of the two drawings is without this pair), the dense matching's mean
cost along the pair, and the share of the other drawings i through which reference -> i -> k
leads to the same curve as reference -> k. ``curve_confidence`` turns it into a number in [0, 1];
``benchmarks/bench_correspond.py --confidence`` measures it as a detector of wrong matches.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

__all__ = ["Evidence", "curve_confidence", "cycle_check", "assignment_regret"]

# Chosen on the bundled sets, Roboto Flex glyphs and one scrambled line of text; checked on Inter,
# Source Serif 4 and two more scrambles of the line (benchmarks/README.md, "Confidence").
MARGIN_FULL = 0.05  # a pair this much cheaper than the next choice of either curve is distinct
REGRET_FULL = 0.75  # ... or one whose removal makes the whole matching dearer by this share of its cost
REGRET_FLOOR = 1e-3  # the pair cost below which a pair counts as perfect (regret relative to at least this)
DENSE_SCALE = 1.5  # dense matching cost at which confidence falls to 1/e (a swung arm's costs reach 0.9)
_BARRED = 1e9  # the cost that keeps a pair out of a matching


@dataclass
class Evidence:
    """What the matching knows about each (drawing, output curve) pair; the reference's row is neutral."""

    margin: np.ndarray  # (n_d, n_c) in [0, 1]: 1 - chosen cost / next choice's cost
    regret: np.ndarray  # (n_d, n_c) >= 0: the cheapest whole matching without this pair costs this much more
    assignment_cost: np.ndarray  # (n_d, n_c) the chosen pair's assignment cost
    dense_cost: np.ndarray  # (n_d, n_c) mean cost per sample along the dense matching's path
    cycle_agreement: np.ndarray  # (n_d, n_c) in [0, 1]: share of paths reference -> i -> k that agree (1: none)
    reference: int

    @property
    def cycle_ok(self) -> np.ndarray:
        """(n_d, n_c) bool: every path reference -> i -> k agrees with reference -> k."""
        return self.cycle_agreement >= 1.0


def curve_confidence(e: Evidence) -> np.ndarray:
    """(n_d, n_c) confidence in [0, 1] of each pair (the reference's row is 1).

    distinct * cycle agreement * exp(-dense cost / DENSE_SCALE), where a pair is distinct when it
    is the cheapest choice of both its curves by a margin, or when the whole matching needs it
    (a swung arm is nearer another curve alone, yet every other matching is much dearer). A pair
    that is only locally second best, that other drawings route elsewhere, or whose points line up
    badly, loses confidence; the magnitude of a comfortable margin does not add to it.
    """
    relative = e.regret / np.maximum(e.assignment_cost, REGRET_FLOOR)
    distinct = np.maximum(np.minimum(1.0, e.margin / MARGIN_FULL), np.minimum(1.0, relative / REGRET_FULL))
    conf = distinct * e.cycle_agreement * np.exp(-e.dense_cost / DENSE_SCALE)
    conf[e.reference] = 1.0
    return conf


def assignment_regret(cost: np.ndarray, partner: np.ndarray) -> np.ndarray:
    """(n_a,) for each matched row j: how much the cheapest one-to-one matching of ``cost`` rises when
    (j, partner[j]) is barred (inf when nothing else is possible, nan for unmatched rows).

    The next choice of one curve alone says little when its rival is itself well matched elsewhere;
    the whole matching's regret counts the chain of changes that barring the pair forces.
    """
    rows = np.nonzero(partner >= 0)[0]
    regret = np.full(len(partner), np.nan)
    finite = np.where(np.isfinite(cost), cost, _BARRED)
    r0, c0 = linear_sum_assignment(finite)
    best = finite[r0, c0].sum()
    for j in rows:
        barred = finite.copy()
        barred[j, partner[j]] = _BARRED
        r, c = linear_sum_assignment(barred)
        extra = barred[r, c].sum() - best
        regret[j] = np.inf if extra >= 0.5 * _BARRED else max(0.0, float(extra))
    return regret


def cycle_check(ref: int, matches, kept, names) -> tuple[np.ndarray, list[str]]:
    """(n_d, n_kept) share of drawings i (not ref, not k) for which reference -> i -> k leads to the
    curve reference -> k chose (1 when there is no such i), and a note for every path that does not."""
    n_d = len(matches)
    agree = np.zeros((n_d, len(kept)))
    paths = np.zeros((n_d, len(kept)))
    notes = []
    for k in range(n_d):
        if k == ref:
            continue
        direct = matches[ref][k].partner[kept]
        for i in range(n_d):
            if i in (ref, k):
                continue
            via = matches[i][k].partner[matches[ref][i].partner[kept]]  # kept curves have a partner in i
            bad = via != direct
            agree[k] += ~bad
            paths[k] += 1
            for j in np.nonzero(bad)[0]:
                notes.append(
                    f"Curve {j}: {names[ref]} -> {names[i]} -> {names[k]} leads to input curve {via[j]} "
                    f"of {names[k]}, the direct match to input curve {direct[j]}."
                )
    share = np.where(paths > 0, agree / np.maximum(paths, 1), 1.0)
    return share, notes
