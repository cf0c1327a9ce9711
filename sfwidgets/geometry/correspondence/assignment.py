"""Which curve of one drawing is which curve of another: similarity alignment and the Hungarian algorithm.

Each drawing is moved to its length-weighted centroid and scaled to unit spread; drawing b is
then turned onto drawing a by Procrustes on the curves matched so far. Two curves cost the root
mean square distance between their evenly resampled points, at the best direction and (closed
curves) start, plus a size term; ``scipy.optimize.linear_sum_assignment`` picks the cheapest
one-to-one matching, and curves left over when the counts differ are returned as unmatched.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..drawing import Drawing
from .attachment import Ends, attachment_costs, ends
from .confidence import assignment_regret
from .roundness import dense_turns, turn_pinning
from .sampling import resample_even

__all__ = [
    "CurveSet",
    "PairMatch",
    "Shapes",
    "shapes",
    "prepare",
    "pair_costs",
    "match_pair",
    "turn_matrix",
    "MIXED_COST",
]

COARSE = 32  # samples per curve for the assignment
MIXED_COST = 1e3  # an open curve against a closed one: allowed only when nothing else is left
SIZE_WEIGHT = 0.15  # weight of |log(length ratio)| beside the normalised distance
PLACE_WEIGHT = 0.3  # weight of the distance between curve centroids beside the shape distance
TURN_WEIGHT = 0.05  # weight of 1 - cos(a curve's own turn relative to the drawing's)
UPRIGHT = 0.3  # pull of the no-turn prior on the drawing's rotation, relative to the curves' evidence
STYLE_WEIGHT = 0.6  # curves of another colour are a little less likely partners
ATTACH_WEIGHT = 0.3  # weight of the attachments of open curves' ends (:mod:`.attachment`)
ROBUST_TURN = np.radians(15.0)  # a curve turned this much away from the drawing counts half
ROBUST_ROUNDS = 4  # reweighting rounds of the drawing's rotation (the first unweighted)
SAME_TURN = np.radians(0.5)  # the robust turn is tried only when it differs from the plain one by more
REFINED_STARTS = 2  # at most this many of the cheapest start turns are refined (the cheapest end wins) ...
CLOSE_START = 1.1  # ... those within this factor of the cheapest start's cost, which cannot tell them apart
TRIAL_TURNS = np.radians([0.0, -30.0, 30.0, -60.0, 60.0])  # start rotations tried (moderate turns)


@dataclass
class CurveSet:
    """One drawing's curves, resampled and normalised (centroid at 0, unit RMS spread)."""

    samples: np.ndarray  # (n_curves, COARSE, 2)
    lengths: np.ndarray  # (n_curves,) arc lengths as shares of the drawing's total
    closed: np.ndarray  # (n_curves,) bool
    centre: np.ndarray  # (2,) centroid in the drawing's coordinates
    scale: float  # spread in the drawing's coordinates
    styles: np.ndarray  # (n_curves,) one integer per distinct (stroke, fill) pair across all drawings
    ends: Ends  # where the ends of open curves touch the other curves
    pinning: np.ndarray  # (n_curves,) how firmly each curve's shape pins its own turn (:mod:`.roundness`)


@dataclass
class PairMatch:
    """Curves of drawing b matched to the curves of drawing a."""

    partner: np.ndarray  # (n_a,) index of b's curve, -1 when none is left
    flip: np.ndarray  # (n_a,) bool: b's curve travels the other way
    shift: np.ndarray  # (n_a,) start of b's (oriented) closed curve, as an arc fraction
    cost: np.ndarray  # (n_a,) cost of the chosen pair (inf when unmatched)
    margin: np.ndarray  # (n_a,) how much cheaper the chosen pair is than the next choice, in [0, 1]
    rotation: np.ndarray  # (2, 2) turns b's normalised coordinates onto a's
    turn: np.ndarray  # (n_a,) each matched curve's own further turn (radians) onto a's curve
    leftover: list[int]  # b's curves matched to no curve of a
    residual: float  # mean cost of the matched pairs
    regret: np.ndarray | None = None  # (n_a,) extra cost of the cheapest whole matching without this pair
    dense_turn: np.ndarray | None = None  # (n_a,) whole turn (radians) the dense matching lays b's curve at


def prepare(drawing: Drawing) -> CurveSet:
    """Evenly resampled, normalised curves of ``drawing``."""
    samples = np.stack([resample_even(c, cl, COARSE) for c, cl in zip(drawing.curves, drawing.closed)])
    lengths = np.array([_length(c, cl) for c, cl in zip(drawing.curves, drawing.closed)])
    w = np.repeat(lengths / max(lengths.sum(), 1e-300), COARSE) / COARSE
    flat = samples.reshape(-1, 2)
    centre = (w[:, None] * flat).sum(axis=0)
    scale = float(np.sqrt((w * ((flat - centre) ** 2).sum(axis=1)).sum()))
    scale = scale if scale > 0 else 1.0
    styles = np.array([hash((st.get("stroke"), st.get("fill"))) for st in drawing.style], dtype=np.int64)
    closed = np.array(drawing.closed, dtype=bool)
    normalised = (samples - centre) / scale
    return CurveSet(
        normalised,
        lengths / lengths.sum(),
        closed,
        centre,
        scale,
        styles,
        ends(normalised, closed),
        turn_pinning(normalised, closed),
    )


def _length(points: np.ndarray, closed: bool) -> float:
    p = np.vstack([points, points[:1]]) if closed else points
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


@dataclass
class Shapes:
    """What does not depend on the drawing's rotation: each pair's shape distance at its own best turn."""

    rms: np.ndarray  # (n_a, n_b, 2 * m): RMS distance per (flip, shift), each pair turned its best way
    turn: np.ndarray  # (n_a, n_b, 2 * m): that turn (radians), for b unrotated
    cos: np.ndarray  # cos(turn)
    sin: np.ndarray  # sin(turn)
    centred_b: np.ndarray  # (n_b, m, 2): b's curves about their centroids


def _both_ways(samples: np.ndarray, closed: np.ndarray) -> np.ndarray:
    """(n, 2, m, 2): each curve forwards and backwards (a closed curve keeps its start)."""
    back = np.where(closed[:, None, None], np.roll(samples[:, ::-1], 1, axis=1), samples[:, ::-1])
    return np.stack([samples, back], axis=1)


def shapes(a: CurveSet, b: CurveSet) -> Shapes:
    """Shape distances of every pair, direction and start, with the 2-D Procrustes turn in closed form.

    With points as complex numbers, c[s] = sum_i a_i conj(b_(i+s)) for every start s at once is a
    cyclic correlation (FFT); |c| is the best overlap over turns and arg c the turn that gives it.
    An open curve has one start only (s = 0).
    """
    sa = a.samples - a.samples.mean(axis=1, keepdims=True)
    sb = b.samples - b.samples.mean(axis=1, keepdims=True)
    m = sa.shape[1]
    za = sa[..., 0] + 1j * sa[..., 1]  # (na, m)
    both = _both_ways(sb, b.closed)
    zb = both[..., 0] + 1j * both[..., 1]  # (nb, 2, m)
    fa, fb = np.fft.fft(za, axis=-1), np.fft.fft(zb, axis=-1)
    corr = np.conj(np.fft.ifft(np.conj(fa)[:, None, None, :] * fb[None], axis=-1))  # (na, nb, 2, m)
    corr = np.where(b.closed[None, :, None, None], corr, corr[..., :1])
    corr = corr.reshape(len(sa), len(sb), 2 * m)
    sq_a = (np.abs(za) ** 2).sum(axis=1)
    sq_b = (np.abs(zb[:, 0]) ** 2).sum(axis=1)
    d2 = (sq_a[:, None, None] + sq_b[None, :, None] - 2 * np.abs(corr)) / m
    turn = np.angle(corr)
    return Shapes(np.sqrt(np.maximum(d2, 0.0)), turn, np.cos(turn), np.sin(turn), sb)


def pair_costs(
    a: CurveSet, b: CurveSet, rotation: np.ndarray, geometry: Shapes | None = None, partner: np.ndarray | None = None
):
    """Cost, flip, shift (arc fraction) and turn of the best way to lay each b curve on each a curve.

    All (n_a, n_b). The cost adds the RMS distance between the curves' shapes (each about its
    own centroid and turned onto the other: a curve may turn on its own, as a hand does), a
    penalty for turning away from the drawing's rotation, a smaller weight of the distance
    between their centroids (curves may move about a drawing), the size term and a style term.
    Given the ``partner`` of each a curve so far, open curves also pay for ends attached to other
    curves that their counterpart's ends are not attached to in the same place.
    """
    geo = geometry if geometry is not None else shapes(a, b)
    bs = b.samples @ rotation.T
    ca, cb = a.samples.mean(axis=1), bs.mean(axis=1)
    na, nb, m = len(ca), len(cb), a.samples.shape[1]
    # where the curves sit: closed curves by their centroids, open ones by their two ends (which
    # tell the two directions of a stroke apart when its shape cannot)
    centres = np.linalg.norm(ca[:, None] - cb[None, :], axis=2)
    ends_a = a.samples[:, [0, -1]]  # (na, 2, 2)
    ends_b = np.stack([bs[:, [0, -1]], bs[:, [-1, 0]]], axis=1)  # (nb, flip, 2, 2)
    gaps = np.linalg.norm(ends_a[:, None, None] - ends_b[None], axis=-1)  # (na, nb, 2, 2)
    ends = gaps.min(axis=-1)  # the nearer pair of ends: a limb turns about the end it is attached by
    place = np.where(b.closed[None, :, None], centres[..., None], ends)
    # 1 - cos(own turn - drawing's turn), with the cosine of a difference expanded
    c, s = rotation[0, 0], rotation[1, 0]
    score = geo.rms + TURN_WEIGHT * (1.0 - (geo.cos * c + geo.sin * s))
    score = score.reshape(na, nb, 2, m) + PLACE_WEIGHT * place[..., None]
    if partner is not None:
        score = score + ATTACH_WEIGHT * attachment_costs(a.ends, b.ends, partner, rotation)[..., None]
    score = score.reshape(na, nb, 2 * m)
    best = np.argmin(score, axis=2)
    shape = np.take_along_axis(score, best[..., None], axis=2)[..., 0]
    own = np.take_along_axis(geo.turn, best[..., None], axis=2)[..., 0] - np.arctan2(s, c)
    pair_turn = np.angle(np.exp(1j * own))
    flip, shift = np.divmod(best, m)
    size = np.abs(np.log(np.maximum(a.lengths[:, None], 1e-12) / np.maximum(b.lengths[None, :], 1e-12)))
    style = (a.styles[:, None] != b.styles[None, :]).astype(float)
    cost = shape + SIZE_WEIGHT * size + STYLE_WEIGHT * style
    cost = np.where(a.closed[:, None] == b.closed[None, :], cost, MIXED_COST + cost)
    return cost, flip.astype(bool), shift / m, pair_turn


def _procrustes_rotations(
    a: CurveSet, b: CurveSet, geo: Shapes, partner, flip, shift, upright: float = UPRIGHT, pinned: bool = False
) -> list[np.ndarray]:
    """Rotations that lay the shapes of b's matched curves (oriented, started, each about its
    centroid) on a's: the drawing's orientation read from its curves, not from where they sit.

    Two candidates: all curves alike, and robust (iteratively reweighted: a curve whose own best
    turn is far from the drawing's, a limb that swung, counts less, so the parts that keep their
    pose, a torso, set the turn). The caller keeps the one the curve costs prefer. ``pinned``
    weights each curve by its pinning too (a circle's coarse start says nothing of the turn).
    """
    rows = np.nonzero(partner >= 0)[0]
    if len(rows) == 0:
        return [np.eye(2)]
    m = a.samples.shape[1]
    sb = geo.centred_b[partner[rows]]
    ways = _both_ways(sb, b.closed[partner[rows]])[np.arange(len(rows)), flip[rows].astype(int)]
    starts = np.round(shift[rows] * m).astype(int) % m
    pb = ways[np.arange(len(rows))[:, None], (np.arange(m)[None, :] + starts[:, None]) % m]  # (r, m, 2)
    pa = a.samples[rows] - a.samples[rows].mean(axis=1, keepdims=True)
    per_curve = np.einsum("rmi,rmj->rij", pb, pa)  # (r, 2, 2): each curve's own cross-covariance
    own = np.arctan2(per_curve[:, 0, 1] - per_curve[:, 1, 0], per_curve[:, 0, 0] + per_curve[:, 1, 1])
    base = np.minimum(a.pinning[rows], b.pinning[partner[rows]]) if pinned else np.ones(len(rows))
    weight = base
    found = []
    for _ in range(ROBUST_ROUNDS):
        r = _rotation_of((weight[:, None, None] * per_curve).sum(axis=0), upright)
        found.append(r)
        away = np.angle(np.exp(1j * (own - np.arctan2(r[1, 0], r[0, 0]))))
        weight = base / (1.0 + (away / ROBUST_TURN) ** 2)
    return [found[0], found[-1]]


def _rotation_of(h: np.ndarray, upright: float = UPRIGHT) -> np.ndarray:
    """The rotation R maximising trace(R h), pulled towards no turn."""
    # Found drawings are mostly upright: a prior towards no turn (adds UPRIGHT * |h| * cos(angle)),
    # so round curves, whose start and turn trade off, keep the turn the rest of the drawing allows.
    h = h + 0.5 * upright * np.linalg.svd(h, compute_uv=False).sum() * np.eye(2)
    u, _, vt = np.linalg.svd(h)
    r = (u @ vt).T
    if np.linalg.det(r) < 0:  # a rotation, never a mirror
        u[:, -1] *= -1
        r = (u @ vt).T
    return r


def _angle(rotation: np.ndarray) -> float:
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def turn_matrix(theta: float) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def _assign(cost: np.ndarray):
    rows, cols = linear_sum_assignment(cost)
    partner = np.full(cost.shape[0], -1)
    partner[rows] = cols
    return partner


def _assigned_cost(cost: np.ndarray) -> float:
    """Mean cost of the cheapest one-to-one matching."""
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].mean())


def match_pair(a: CurveSet, b: CurveSet, rotation: np.ndarray | None = None, rounds: int = 4) -> PairMatch:
    """Match b's curves to a's: the best few of a few start turns (or the one given), refined by Procrustes.

    Each round assigns the curves at the current turn, estimates the turn again from the curves
    so matched (plainly and robustly, :func:`_procrustes_rotations`) and keeps the estimate whose
    assignment costs least; the attachments of open curves join from the second round on, once
    a first assignment says which curve is which. Start turns nearly as cheap as the best
    (``CLOSE_START``, at most ``REFINED_STARTS``) are refined too and the cheapest end wins: a
    start that looks a little dearer (fronds fanned round a trunk, each as near its neighbour's
    place as its own) may lead to the right match.
    """
    geo = shapes(a, b)
    starts = [rotation] if rotation is not None else [turn_matrix(t) for t in TRIAL_TURNS]
    tried = sorted(((pair_costs(a, b, t, geo), t) for t in starts), key=lambda c: _assigned_cost(c[0][0]))
    best = _assigned_cost(tried[0][0][0])
    close = [c for c in tried[:REFINED_STARTS] if _assigned_cost(c[0][0]) <= CLOSE_START * best]
    ends = [_refine(a, b, geo, costs, r, rounds) for costs, r in close]
    costs, r = min(ends, key=lambda e: _assigned_cost(e[0][0]))
    cost, flip, shift, turn = costs  # at the turn r and the attachments of its assignment
    match = _summarise(cost, flip, shift, turn, _assign(cost), r)
    match.dense_turn = _dense_turns(a, b, geo, match)
    return match


def _dense_turns(a: CurveSet, b: CurveSet, geo: Shapes, match: PairMatch) -> np.ndarray:
    """Each matched curve's whole turn for the dense matching: barely pinned curves led towards the
    pinned curves' turn where those agree (:func:`.roundness.dense_turns`)."""
    rows = np.nonzero(match.partner >= 0)[0]
    out = match.turn + _angle(match.rotation)
    if len(rows) == 0:
        return out
    free = _procrustes_rotations(a, b, geo, match.partner, match.flip, match.shift, upright=0.0, pinned=True)[-1]
    pinning = np.minimum(a.pinning[rows], b.pinning[match.partner[rows]])
    out[rows] = dense_turns(out[rows], _angle(free), pinning, a.lengths[rows])
    return out


def _refine(a: CurveSet, b: CurveSet, geo: Shapes, costs, r: np.ndarray, rounds: int):
    """Rounds of assignment and turn estimation from the start turn r (whose ``pair_costs`` are ``costs``)."""
    partner = None  # the attachments need a first matching of the curves they attach to
    attached = bool(a.ends.weight.any() and b.ends.weight.any())
    for _ in range(rounds):
        cost, flip, shift, _ = costs
        new_partner = _assign(cost)
        rows = np.nonzero(new_partner >= 0)[0]
        fl = np.zeros(len(new_partner), bool)
        sh = np.zeros(len(new_partner))
        fl[rows], sh[rows] = flip[rows, new_partner[rows]], shift[rows, new_partner[rows]]
        candidates = _procrustes_rotations(a, b, geo, new_partner, fl, sh)
        if len(candidates) > 1 and abs(_angle(candidates[0].T @ candidates[1])) <= SAME_TURN:
            candidates = candidates[:1]
        evaluated = [(pair_costs(a, b, t, geo, new_partner), t) for t in candidates]
        costs, new_r = min(evaluated, key=lambda c: _assigned_cost(c[0][0]))
        same_partners = not attached or (partner is not None and np.array_equal(new_partner, partner))
        settled = np.allclose(new_r, r, atol=1e-6) and same_partners
        r, partner = new_r, new_partner
        if settled:
            break
    return costs, r


def _summarise(cost, flip, shift, turn, partner, rotation) -> PairMatch:
    na, nb = cost.shape
    rows = np.nonzero(partner >= 0)[0]
    chosen = np.full(na, np.inf)
    chosen[rows] = cost[rows, partner[rows]]
    # the next choice for row j: any other b curve, or any other a curve for its partner
    others = cost.copy()
    others[rows, partner[rows]] = np.inf
    runner = np.minimum(others.min(axis=1, initial=np.inf)[rows], others.min(axis=0, initial=np.inf)[partner[rows]])
    margin = np.zeros(na)
    ratio = chosen[rows] / np.maximum(runner, 1e-12)
    margin[rows] = np.where(np.isfinite(runner), np.maximum(0.0, 1.0 - ratio), 1.0)
    fl = np.zeros(na, bool)
    sh = np.zeros(na)
    fl[rows], sh[rows] = flip[rows, partner[rows]], shift[rows, partner[rows]]
    tu = np.zeros(na)
    tu[rows] = turn[rows, partner[rows]]
    leftover = sorted(set(range(nb)) - set(partner[rows].tolist()))
    residual = float(chosen[rows].mean()) if len(rows) else np.inf
    return PairMatch(
        partner, fl, sh, chosen, margin, rotation, tu, leftover, residual, assignment_regret(cost, partner)
    )
