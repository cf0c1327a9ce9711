"""``correspond``: found drawings (curves in any order, direction, start, sampling) to registered ones.

1. Every drawing is matched to every other (curve assignment after a similarity alignment,
   :mod:`.assignment`); the reference is the medoid among the drawings with the most common
   curve count, and the other pairs check that the matching is cycle consistent
   (reference -> i -> k agrees with reference -> k).
2. Each matched pair of curves is aligned point by point (:mod:`.dense`), closed curves from
   the best few start points.
3. Every drawing's curve is sampled at the parameters matched to the reference's samples, so
   all outputs have the same point counts and each point lies on its input curve.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np

from ..drawing import Drawing
from ..registration import RegistrationError
from .assignment import MIXED_COST, PairMatch, match_pair, prepare, turn_matrix
from .confidence import Evidence, curve_confidence, cycle_check
from .dense import DENSE, cost_batch, features, warp_batch
from .result import Correspondence, provide_matcher
from .sampling import at_fractions, even_fractions, oriented, resample_even, turning, vertex_fractions
from .unequal import propose

__all__ = ["correspond", "CorrespondenceError"]

START_CANDIDATES = 3  # closed curves: start points tried by the dense matching
BATCH = 256  # curve pairs per dynamic-programming batch (bounds memory)


class CorrespondenceError(RegistrationError):
    """The drawings cannot be put in correspondence; the message names the drawing and curve."""


def _check(drawings, names) -> tuple[list[Drawing], list[str]]:
    if isinstance(drawings, Drawing):
        raise CorrespondenceError("drawings must be a list of Drawing, got one Drawing")
    drawings = list(drawings)
    if len(drawings) < 2:
        raise CorrespondenceError(f"correspond needs at least 2 drawings, got {len(drawings)}")
    if names is None:
        names = [f"drawing {k}" for k in range(len(drawings))]
    names = [str(n) for n in names]
    if len(names) != len(drawings):
        raise CorrespondenceError(f"names has {len(names)} entries for {len(drawings)} drawings")
    for k, d in enumerate(drawings):
        if not isinstance(d, Drawing):
            raise CorrespondenceError(f"{names[k]} is a {type(d).__name__}, not a Drawing")
        if not d.curves:
            raise CorrespondenceError(f"{names[k]} has no curves")
        for c, (pts, closed) in enumerate(zip(d.curves, d.closed)):
            if len(pts) < 2:
                raise CorrespondenceError(f"{names[k]}, curve {c} has {len(pts)} point; it needs at least 2")
            p = np.vstack([pts, pts[:1]]) if closed else pts
            if not np.linalg.norm(np.diff(p, axis=0), axis=1).sum() > 0:
                raise CorrespondenceError(f"{names[k]}, curve {c} has zero length (all its points coincide)")
    return drawings, names


def _reference(drawings, matches) -> int:
    n_curves = [len(d.curves) for d in drawings]
    common = Counter(n_curves).most_common(1)[0][0]
    candidates = [k for k, n in enumerate(n_curves) if n == common]
    spread = [sum(matches[k][i].residual for i in range(len(drawings)) if i != k) for k in candidates]
    return candidates[int(np.argmin(spread))]


def _backwards(match: PairMatch, n_b: int) -> PairMatch:
    """The curve matching of a pair read from the other side (partners and residual only)."""
    partner = np.full(n_b, -1)
    rows = np.nonzero(match.partner >= 0)[0]
    partner[match.partner[rows]] = rows
    cost = np.full(n_b, np.inf)
    cost[match.partner[rows]] = match.cost[rows]
    zeros = np.zeros(n_b)
    left = [int(j) for j in np.nonzero(match.partner < 0)[0]]
    return PairMatch(partner, zeros.astype(bool), zeros, cost, zeros, match.rotation.T, zeros, left, match.residual)


def _dense_maps(drawings, sets, matches, ref, kept):
    """For each drawing k != ref and output curve j: (ref dense fractions, k fractions, cost)."""
    jobs = []
    for k in range(len(drawings)):
        if k == ref:
            continue
        m: PairMatch = matches[ref][k]
        assert m.dense_turn is not None  # match_pair sets it; only _backwards' reversed matches lack it
        for jj, j in enumerate(kept):
            b = int(m.partner[j])
            closed = drawings[ref].closed[j]
            fa = features(drawings[ref].curves[j], closed, np.eye(2))
            fb = features(
                oriented(drawings[k].curves[b], drawings[k].closed[b], bool(m.flip[j])),
                closed,
                turn_matrix(m.dense_turn[j]),
            )
            jobs.append((k, jj, closed, fa, fb, m.shift[j]))
    grids = cost_batch([(fa, fb) for _, _, _, fa, fb, _ in jobs]) if jobs else np.zeros((0, DENSE, DENSE))
    # closed pairs: start points where the arc-length diagonal is cheapest, and the assignment's own start
    cand_cost, cand_shift, cand_job, cand_closed = [], [], [], []
    idx = np.arange(DENSE)
    for q, (_, _, closed, _, _, shift) in enumerate(jobs):
        if not closed:
            cand_cost.append(grids[q])
            cand_shift.append(0)
            cand_job.append(q)
            cand_closed.append(False)
            continue
        diag = grids[q][idx[:, None], (idx[:, None] + idx[None, :]) % DENSE].sum(axis=0)  # diag[s]
        shifts = set(np.argsort(diag)[:START_CANDIDATES].tolist()) | {int(round(shift * DENSE)) % DENSE}
        for s in sorted(shifts):
            cand_cost.append(np.roll(grids[q], -s, axis=1))
            cand_shift.append(s)
            cand_job.append(q)
            cand_closed.append(True)
    best: dict[int, tuple] = {}
    for lo in range(0, len(cand_cost), BATCH):
        cost, pos = warp_batch(np.stack(cand_cost[lo : lo + BATCH]), np.array(cand_closed[lo : lo + BATCH]))
        for r in range(len(cost)):
            q = cand_job[lo + r]
            if q not in best or cost[r] < best[q][0]:
                best[q] = (float(cost[r]), cand_shift[lo + r], pos[r])
    out = {}
    for q, (k, jj, closed, _, _, _) in enumerate(jobs):
        c, s, pos = best[q]
        along_a = even_fractions(DENSE, closed)
        along_b = (s + pos) / DENSE if closed else pos / (DENSE - 1)
        if closed:  # the path returns to its start one lap later
            along_a, along_b = np.append(along_a, 1.0), np.append(along_b, along_b[0] + 1.0)
        out[k, jj] = (along_a, along_b, c)
    return out


def correspond(
    drawings: Sequence[Drawing],
    *,
    reference: int | None = None,
    points_per_curve=None,
    anchors_per_curve: int = 4,
    names: Sequence[str] | None = None,
) -> Correspondence:
    """Register found drawings: match their curves (order, direction, start) and their points.

    Parameters
    ----------
    drawings : two or more drawings of the same subject; curves may differ in order,
        direction, start point (closed curves), point count and spacing, and the drawings in
        position, scale and a moderate rotation (up to about 60 degrees).
    reference : the drawing whose curve order the result takes; None picks the medoid of the
        drawings with the most common curve count.
    points_per_curve : None (per curve, the largest input point count), or an int for all curves.
    anchors_per_curve : how many anchors to propose per curve, at the reference's sharpest turns
        (closed curves: their start is one of them); at most a quarter of the curve's smallest
        input point count, so a short curve keeps points between its anchors.
    names : the drawings' names for the report (default "drawing k").

    Curves that have no partner in every drawing are left out of the result and named, with a
    proposal (``Correspondence.proposals``: merge, split or drop) that ``Correspondence.apply``
    carries out before matching again.
    """
    drawings, names = _check(drawings, names)
    n_d = len(drawings)
    if points_per_curve is not None and (
        isinstance(points_per_curve, bool)
        or not isinstance(points_per_curve, (int, np.integer))
        or points_per_curve < 2
    ):
        raise CorrespondenceError(f"points_per_curve must be None or an int >= 2, got {points_per_curve!r}")
    if reference is not None and (
        isinstance(reference, bool) or not isinstance(reference, (int, np.integer)) or not 0 <= reference < n_d
    ):
        raise CorrespondenceError(f"reference must be a drawing index in [0, {n_d - 1}], got {reference!r}")
    sets = [prepare(d) for d in drawings]
    matches: list[list] = [[None] * n_d for _ in range(n_d)]
    for a in range(n_d):  # each unordered pair once; b -> a reads the same match backwards
        for b in range(a + 1, n_d):
            matches[a][b] = match_pair(sets[a], sets[b])
            matches[b][a] = _backwards(matches[a][b], len(drawings[b].curves))
    ref = _reference(drawings, matches) if reference is None else int(reference)
    for k in range(ref):  # the reference's own matches in full (flips, starts, turns from its side)
        matches[ref][k] = match_pair(sets[ref], sets[k])
    others = [k for k in range(n_d) if k != ref]
    n_ref = len(drawings[ref].curves)
    kept = [j for j in range(n_ref) if all(matches[ref][k].partner[j] >= 0 for k in others)]
    if not kept:
        raise CorrespondenceError(f"no curve of {names[ref]} has a partner in every other drawing")
    proposals = [p for k in others for p in propose(sets[ref], sets[k], matches[ref][k], k, names[k], names[ref])]
    cycle_agreement, notes = cycle_check(ref, matches, kept, names)
    for k in others:
        for jj, j in enumerate(kept):
            if matches[ref][k].cost[j] >= MIXED_COST:
                notes.append(f"Curve {jj}: open in one drawing, closed in the other ({names[k]}).")
    maps = _dense_maps(drawings, sets, matches, ref, kept)

    curve_map = [[0] * len(kept) for _ in range(n_d)]
    flips = [[False] * len(kept) for _ in range(n_d)]
    starts = [[0.0] * len(kept) for _ in range(n_d)]
    margin, regret, assigned, dense = (
        np.ones((n_d, len(kept))),
        np.full((n_d, len(kept)), np.inf),
        np.zeros((n_d, len(kept))),
        np.zeros((n_d, len(kept))),
    )
    out_curves: list[list[np.ndarray]] = [[] for _ in range(n_d)]
    anchors = []
    for jj, j in enumerate(kept):
        closed = drawings[ref].closed[j]
        ref_curve = drawings[ref].curves[j]
        sizes = [len(ref_curve)] + [len(drawings[k].curves[matches[ref][k].partner[j]]) for k in others]
        n_out = int(points_per_curve) if points_per_curve is not None else max(sizes)
        frac = vertex_fractions(ref_curve, closed) if n_out == len(ref_curve) else even_fractions(n_out, closed)
        curve_map[ref][jj] = j
        out_curves[ref].append(at_fractions(ref_curve, closed, frac))
        # a short curve gets fewer anchors: each needs points of its own between its neighbours
        anchor_t = _anchor_fractions(ref_curve, closed, min(anchors_per_curve, min(sizes) // 4))
        entries = {ref: anchor_t}
        for k in others:
            m = matches[ref][k]
            b = int(m.partner[j])
            t, u, c = maps[k, jj]
            curve = oriented(drawings[k].curves[b], drawings[k].closed[b], bool(m.flip[j]))
            curve_map[k][jj], flips[k][jj] = b, bool(m.flip[j])
            out_curves[k].append(at_fractions(curve, closed, np.interp(frac, t, u)))
            entries[k] = np.interp(anchor_t, t, u) % 1.0
            starts[k][jj] = float(u[0] % 1.0) if closed else 0.0
            margin[k, jj], regret[k, jj], assigned[k, jj], dense[k, jj] = m.margin[j], m.regret[j], m.cost[j], c
        if len(anchor_t):
            for a in range(len(anchor_t)):
                anchors.append((jj, [float(entries[k][a]) for k in range(n_d)]))
    arranged = [
        Drawing(
            [oriented(d.curves[curve_map[k][jj]], d.closed[curve_map[k][jj]], flips[k][jj]) for jj in range(len(kept))],
            closed=[d.closed[curve_map[k][jj]] for jj in range(len(kept))],
            style=[d.style[curve_map[k][jj]] for jj in range(len(kept))],
        )
        for k, d in enumerate(drawings)
    ]
    registered = [Drawing(out_curves[k], closed=arranged[k].closed, style=arranged[k].style) for k in range(n_d)]
    evidence = Evidence(margin, regret, assigned, dense, cycle_agreement, ref)
    conf = curve_confidence(evidence)
    others_conf = conf[others] if others else conf
    return Correspondence(
        drawings=registered,
        curve_map=curve_map,
        reversed=flips,
        starts=starts,
        anchors=anchors,
        confidence=others_conf.min(axis=0),
        confidence_by_drawing=conf,
        evidence=evidence,
        reference=ref,
        arranged=arranged,
        proposals=proposals,
        notes=notes,
        names=names,
        inputs=drawings,
        options={"reference": reference, "points_per_curve": points_per_curve, "anchors_per_curve": anchors_per_curve},
    )


provide_matcher(correspond)


def _anchor_fractions(curve: np.ndarray, closed: bool, count: int) -> np.ndarray:
    """Arc fractions of the reference curve's sharpest turns (closed curves: its start first)."""
    if count <= 0:
        return np.zeros(0)
    s = resample_even(curve, closed, DENSE)
    turn = np.abs(turning(s, closed, smooth=1.0))
    peaks = np.nonzero((turn >= np.roll(turn, 1)) & (turn > np.roll(turn, -1)))[0]
    if not closed:
        peaks = peaks[(peaks > 1) & (peaks < DENSE - 2)]
    peaks = peaks[np.argsort(-turn[peaks])][: count - 1 if closed else count]
    t = even_fractions(DENSE, closed)[np.sort(peaks)]
    if closed:
        t = np.concatenate([[0.0], t[t > 0]])
    return t
