"""The confidence of sf.correspond: its evidence (whole-matching regret, cycle agreement) and that it
does not flag right matches of a figure whose limbs swing (issue #19)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.geometry.correspondence.confidence import (
    Evidence,
    assignment_regret,
    curve_confidence,
    cycle_check,
)
from sfwidgets.geometry.correspondence.truth import score, scramble


def test_regret_counts_the_whole_matching():
    # row 0's chosen partner (column 1) is not its cheapest column, yet any other matching costs 4.75 more
    cost = np.array([[0.1, 0.2], [0.15, 5.0]])
    regret = assignment_regret(cost, np.array([1, 0]))
    assert regret == pytest.approx([4.75, 4.75])
    # one column for two rows: barring the chosen pair gives the column to the other row
    assert assignment_regret(np.array([[1.0], [3.0]]), np.array([0, -1])) == pytest.approx([2.0, np.nan], nan_ok=True)
    assert assignment_regret(np.array([[1.0]]), np.array([0])).tolist() == [np.inf]  # nothing else possible
    assert assignment_regret(np.ones((2, 2)), np.array([0, 1])).tolist() == [0.0, 0.0]  # a tie: no regret


def _evidence(margin, regret, cost, dense, agree):
    rows = [np.ones(len(margin)), np.inf * np.ones(len(margin)), np.zeros(len(margin)), np.zeros(len(margin))]
    ref = [rows[0], rows[1], rows[2], rows[3], np.ones(len(margin))]
    got = [margin, regret, cost, dense, agree]
    return Evidence(*[np.array([r, np.asarray(g, float)]) for r, g in zip(ref, got)], reference=0)


def test_confidence_of_each_kind_of_doubt():
    # distinct by margin only; by regret only (a swung arm); neither; other drawings disagree; points far off
    e = _evidence(
        margin=[0.6, 0.0, 0.0, 0.6, 0.6],
        regret=[0.01, 0.16, 0.01, 1.0, 1.0],
        cost=[0.2, 0.2, 0.2, 0.2, 0.2],
        dense=[0.05, 0.05, 0.05, 0.05, 2.0],
        agree=[1.0, 1.0, 1.0, 0.25, 1.0],
    )
    conf = curve_confidence(e)
    assert conf[0].tolist() == [1.0] * 5  # the reference's own row
    assert conf[1, 0] > 0.9 and conf[1, 1] > 0.9
    assert conf[1, 2] < 0.1 and conf[1, 3] < 0.3 and conf[1, 4] < 0.3
    assert np.all((conf >= 0) & (conf <= 1))


def test_cycle_agreement_is_the_share_of_paths_that_agree():
    ident, swap = np.array([0, 1]), np.array([1, 0])
    m = [[SimpleNamespace(partner=ident) for _ in range(4)] for _ in range(4)]
    m[0][3] = SimpleNamespace(partner=swap)  # reference -> 3 alone says the two curves trade places
    share, notes = cycle_check(0, m, [0, 1], [f"d{k}" for k in range(4)])
    assert share[3].tolist() == [0.0, 0.0]  # neither path through 1 or 2 agrees with it
    assert share[1].tolist() == [0.5, 0.5] and share[2].tolist() == [0.5, 0.5]  # only the path through 3 fails
    assert share[0].tolist() == [1.0, 1.0]
    assert len(notes) == 8  # 2 curves x (1 -> via 3, 2 -> via 3, 3 -> via 1, 3 -> via 2)
    # three drawings: one path each, which either agrees or not (the two cannot tell which one is wrong)
    m3 = [[SimpleNamespace(partner=ident) for _ in range(3)] for _ in range(3)]
    assert cycle_check(0, m3, [0, 1], ["a", "b", "c"])[0].tolist() == [[1.0, 1.0]] * 3
    m3[0][2] = SimpleNamespace(partner=swap)
    share, _ = cycle_check(0, m3, [0, 1], ["a", "b", "c"])
    assert share.tolist() == [[1.0, 1.0], [0.0, 0.0], [0.0, 0.0]]
    assert "Curve 0: d0 -> d1 -> d3 leads to input curve 0 of d3, the direct match to input curve 1." in notes


@pytest.mark.parametrize("seed", [0, 2])
def test_right_matches_of_a_swinging_figure_are_not_flagged(seed):
    """Before, every scramble of 'figure' had 3 of its 6 right curves flagged unsure (margin 0: a swung
    arm is nearer another curve alone; dense costs of 0.8 for a bent limb)."""
    ex = sf.examples.load("figure")
    rng = np.random.default_rng(seed)
    scr = [scramble(d, rng, turn_degrees=20) for d in ex.drawings]
    c = sf.correspond([s.drawing for s in scr])
    sc = score(c, scr)
    assert sc.right == sc.total
    assert c.low_confidence == [] and "Every curve was matched with confidence." in c.report
