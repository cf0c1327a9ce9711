"""Limbs that swing about their joints keep their direction: the attachments of curve ends."""

from __future__ import annotations

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.geometry.correspondence import correspond
from sfwidgets.geometry.correspondence.assignment import match_pair, prepare
from sfwidgets.geometry.correspondence.attachment import attachment_costs, ends
from sfwidgets.geometry.correspondence.truth import score, scramble


@pytest.mark.parametrize("name", ["figure", "figure6"])
def test_swinging_limbs_are_matched_the_right_way_round(name):
    """Arms down, up and akimbo: before the attachments, 8-17 % of the limbs came back reversed."""
    ex = sf.examples.load(name)
    rng = np.random.default_rng(1000)
    scr = [scramble(d, rng) for d in ex.drawings]
    sc = score(correspond([s.drawing for s in scr]), scr)
    assert sc.right == sc.total


def test_every_pair_of_poses_keeps_the_limbs_direction():
    """Each pair of the six poses alone (no help from the others): every limb runs shoulder first."""
    drawings = sf.examples.load("figure6").drawings
    sets = [prepare(d) for d in drawings]
    for a in range(len(sets)):
        for b in range(a + 1, len(sets)):
            m = match_pair(sets[a], sets[b])
            assert not m.flip[2:].any(), (a, b, m.flip)


def _torso_and_arm(arm_angle):
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    torso = np.column_stack([np.cos(t), 2 * np.sin(t)])
    shoulder = np.array([0.0, -2.0])
    reach = np.linspace(0, 2.0, 12)[:, None] * np.array([np.cos(arm_angle), np.sin(arm_angle)])
    return sf.Drawing([torso, shoulder + reach], closed=[True, False])


def test_a_shoulder_end_pays_for_being_read_as_a_free_hand():
    a = prepare(_torso_and_arm(-2.0))
    b = prepare(_torso_and_arm(2.5))  # the arm swung by more than 180 degrees about its shoulder
    assert a.ends.weight[1, 0, 0] > 0.9 and a.ends.weight[1, 1, 0] < 0.01  # shoulder on, hand off
    assert not a.ends.weight[0].any()  # a closed curve has no ends
    cost = attachment_costs(a.ends, b.ends, np.array([0, 1]), np.eye(2))
    assert cost[1, 1, 0] < 0.1 < 1.5 < cost[1, 1, 1]  # as drawn: agreed; reversed: shoulder against hand
    assert not match_pair(a, b).flip[1]


def test_ends_far_from_every_curve_are_not_attached():
    apart = sf.Drawing([np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[5.0, 5.0], [6.0, 5.0]])], closed=False)
    assert ends(prepare(apart).samples, np.array([False, False])).weight.max() < 1e-6


def test_fronds_fanned_round_a_trunk_are_not_matched_one_place_along():
    """A start turn only a little dearer than the best leads to the right fronds (refined too)."""
    ex = sf.examples.load("palm")
    rng = np.random.default_rng(1000)
    scr = [scramble(d, rng) for d in ex.drawings]
    c = correspond([s.drawing for s in scr])
    sc = score(c, scr)
    # all but drawing 3's fronds 3 and 4, which the artist's registration stores the other way round
    assert sc.right == sc.total - 2
    swapped = [int(scr[3].order[c.curve_map[3][j]]) for j in range(len(c.counts))]
    truth = [int(scr[c.reference].order[c.curve_map[c.reference][j]]) for j in range(len(c.counts))]
    assert {(t, s) for t, s in zip(truth, swapped) if t != s} == {(3, 4), (4, 3)}


def _square():
    """A closed unit-ish square about the origin, corners and edge midpoints only (8 samples)."""
    return np.array([[-1, -1], [0, -1], [1, -1], [1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0]], dtype=float)


def test_an_end_between_two_samples_is_measured_to_the_segment_and_its_place_is_exact():
    from sfwidgets.geometry.correspondence.attachment import ATTACH_REACH

    # a closed hexagon of side 0.3 (no three samples in line); its closing edge runs from the last
    # sample to the first, and the arm's end lies 0.02 outside it, at 40 % of its length
    angle = np.radians(np.arange(6) * 60.0)
    ring = 0.3 * np.column_stack([np.cos(angle), np.sin(angle)])
    a, b = ring[-1], ring[0]
    normal = np.array([(b - a)[1], -(b - a)[0]]) / np.linalg.norm(b - a)  # points away from the centre
    foot = a + 0.4 * (b - a)
    tip = foot + 0.02 * normal
    arm = tip + np.outer(np.linspace(0, 1, 6), normal)
    e = ends(np.stack([ring, arm]), np.array([True, False]))
    assert e.weight[1, 0, 0] == pytest.approx(np.exp(-((0.02 / ATTACH_REACH) ** 2)), rel=1e-9)
    assert e.weight[1, 1, 0] < 1e-12 and e.weight[0].max() == 0 and e.weight[1, :, 1].max() == 0
    spread = np.sqrt((ring**2).sum(axis=1).mean())
    assert e.place[1, 0, 0] == pytest.approx(foot / spread, abs=1e-12)


def test_a_drawing_of_closed_curves_has_no_attachments():
    e = ends(np.stack([_square(), 0.5 * _square()]), np.array([True, True]))
    assert e.weight.shape == (2, 2, 2) and e.place.shape == (2, 2, 2, 2)
    assert not e.weight.any() and not e.place.any()


def test_attachments_to_unmatched_curves_do_not_count_and_places_disagree_by_distance():
    square = _square()
    arm = np.array([[-1.0, -0.25]] + [[-1.0 - 0.5 * i, -0.25] for i in range(1, 8)])
    a = ends(np.stack([square, arm]), np.array([True, False]))
    moved = arm + np.array([0.0, 0.5])  # attached half a side higher: 0.5 / spread apart on the square
    b = ends(np.stack([square, moved]), np.array([True, False]))
    w = a.weight[1, 0, 0]
    assert w == pytest.approx(1.0) and b.weight[1, 0, 0] == pytest.approx(1.0)
    apart = 0.5 / np.sqrt((square**2).sum(axis=1).mean())
    cost = attachment_costs(a, b, np.array([0, 1]), np.eye(2))
    assert cost[1, 1, 0] == pytest.approx(apart, abs=1e-9)  # same curve, other place: 0 + min(w) * apart
    assert cost[1, 1, 1] == pytest.approx(2.0, abs=1e-9)  # read backwards: the shoulder meets a free hand twice
    far = ends(np.stack([square, arm + np.array([0.0, 3.0])]), np.array([True, False]))
    far.weight[1, 0, 0], far.place[1, 0, 0] = 1.0, far.place[1, 0, 0] + 2.0  # places 2 spreads apart
    assert attachment_costs(a, far, np.array([0, 1]), np.eye(2))[1, 1, 0] == pytest.approx(1.0, abs=1e-6)
    # the square unmatched: b's attachment to it does not count, a's is still missed once
    assert attachment_costs(a, b, np.array([-1, 1]), np.eye(2))[1, 1, 0] == pytest.approx(1.0, abs=1e-9)
