"""Where the ends of open curves touch other curves: a relation a limb keeps however far it swings.

An arm that swings about its shoulder changes its shape and where its hand is, but its shoulder
end stays on the torso, at the same place on the torso. Each end of an open curve gets, for
every other curve of its drawing, how firmly it is attached (1 touching, falling to 0 within a
few hundredths of the drawing's spread) and where it touches, relative to that curve (about its
centroid, in units of its spread, so the place reads the same when the drawing moves, scales or
turns). Two curves laid on each other in one direction pay for every attachment that one end
has and its counterpart lacks, and for attachments to the same (matched) curve at other places;
read the other way round, the ends swap. Closed curves have no ends and pay nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Ends", "ends", "attachment_costs", "ATTACH_REACH", "ATTACH_PLACE"]

ATTACH_REACH = 0.1  # an end this far from a curve (drawing spreads) is attached with weight 1/e
ATTACH_PLACE = 1.0  # places on the same curve this far apart (its spreads) disagree fully
HELD = 1e-3  # weaker attachments are left out of the pairing (their share of a cost is below this)


@dataclass
class Ends:
    """The attachments of every curve end of one drawing (normalised coordinates)."""

    weight: np.ndarray  # (n, 2, n): end e of curve c attached to curve x (0 for c itself and closed c)
    place: np.ndarray  # (n, 2, n, 2): nearest point of x to that end, about x's centroid over x's spread


def ends(samples: np.ndarray, closed: np.ndarray) -> Ends:
    """Attachments of the ends of each open curve of ``samples`` ((n, m, 2), normalised) to the others."""
    n, m, _ = samples.shape
    weight = np.zeros((n, 2, n))
    place = np.zeros((n, 2, n, 2))
    open_ = np.nonzero(~closed)[0]
    if len(open_) == 0:
        return Ends(weight, place)
    tips = samples[open_][:, [0, -1]].reshape(-1, 2)  # (2k, 2)
    start = samples
    after = np.concatenate([samples[:, 1:], samples[:, -1:]], axis=1)  # an open curve's last "segment" is a point
    seg = np.where(closed[:, None, None], np.roll(samples, -1, axis=1), after) - start  # (n, m, 2)
    rel = tips[:, None, None, :] - start[None]  # (2k, n, m, 2)
    t = np.clip((rel * seg[None]).sum(axis=-1) / np.maximum((seg**2).sum(axis=-1), 1e-300)[None], 0.0, 1.0)
    near = start[None] + t[..., None] * seg[None]  # (2k, n, m, 2)
    dist = np.linalg.norm(tips[:, None, None, :] - near, axis=-1)  # (2k, n, m)
    best = np.argmin(dist, axis=2)  # (2k, n)
    gap = np.take_along_axis(dist, best[..., None], axis=2)[..., 0]
    point = np.take_along_axis(near, best[..., None, None], axis=2)[:, :, 0]  # (2k, n, 2)
    centre = samples.mean(axis=1)  # (n, 2)
    spread = np.sqrt(((samples - centre[:, None]) ** 2).sum(axis=-1).mean(axis=1))
    place[open_] = ((point - centre[None]) / np.maximum(spread, 1e-12)[None, :, None]).reshape(len(open_), 2, n, 2)
    weight[open_] = np.exp(-((gap / ATTACH_REACH) ** 2)).reshape(len(open_), 2, n)
    weight[np.arange(n), :, np.arange(n)] = 0.0  # a curve is not attached to itself
    return Ends(weight, place)


def attachment_costs(a: Ends, b: Ends, partner: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """(n_a, n_b, 2): how badly the ends of b's curve j' (as is, flipped) keep the attachments of a's curve j.

    ``partner[x]`` is b's curve matched to a's curve x (-1 for none), ``rotation`` turns b's
    normalised coordinates onto a's. Per pair of ends and attached-to curve x: the difference
    of the two weights, plus the smaller weight times the disagreement of the two places. As
    |wa - wb| + min(wa, wb) d = wa + wb - min(wa, wb) (2 - d), only the few attachments held in
    both drawings are paired one by one.
    """
    n_a, n_b = a.weight.shape[0], b.weight.shape[0]
    matched = np.nonzero(partner >= 0)[0]
    of_b = np.full(n_b, -1)  # a's curve matched to each b curve
    of_b[partner[matched]] = matched
    wb = np.where(of_b[None, None, :] >= 0, b.weight, 0.0)  # attachments to unmatched curves do not count
    cost = np.zeros((n_a, n_b, 2))
    cost += a.weight.sum(axis=(1, 2))[:, None, None] + wb.sum(axis=(1, 2))[None, :, None]
    held_a = np.argwhere(a.weight > HELD)  # (c, e, x)
    held_b = np.argwhere(wb > HELD)  # (d, e', y)
    if len(held_a) == 0 or len(held_b) == 0:
        return cost
    p, q = np.nonzero(held_a[:, 2][:, None] == of_b[held_b[:, 2]][None, :])  # same (matched) curve
    ca, ea, xa = held_a[p].T
    cb, eb, yb = held_b[q].T
    w = np.minimum(a.weight[ca, ea, xa], wb[cb, eb, yb])
    apart = np.linalg.norm(a.place[ca, ea, xa] - b.place[cb, eb, yb] @ rotation.T, axis=-1)
    np.add.at(cost, (ca, cb, (ea != eb).astype(int)), -w * (2.0 - np.minimum(1.0, apart / ATTACH_PLACE)))
    return cost
