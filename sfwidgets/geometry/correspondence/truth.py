"""Measuring a correspondence against a known one: scramble registered drawings, then score the result.

``scramble`` shuffles a registered drawing's curves, reverses some, starts closed curves
elsewhere, resamples them at other point counts and moves, scales and turns the drawing, and
remembers where every new point came from (its fractional point index on the original curve).
``score`` then says, for a :class:`Correspondence` of scrambled drawings, which curves were
matched to the right partner in the right direction and how far along its curve each output
point is from where the original registration puts it, as a fraction of the curve's length.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..drawing import Drawing
from ..registration import arc_table
from .result import Correspondence

__all__ = ["Scrambled", "scramble", "score", "Score", "PairVerdict", "index_to_fraction", "input_index"]


@dataclass
class Scrambled:
    """A scrambled copy of a registered drawing, with the way back."""

    drawing: Drawing
    order: np.ndarray  # order[b]: the original curve that became input curve b
    flipped: np.ndarray  # flipped[b]: input curve b runs against the original
    index: list[np.ndarray]  # index[b][i]: fractional point index on the original curve of vertex i
    scale: float
    rotation: np.ndarray
    offset: np.ndarray
    original: Drawing

    def to_original(self, points: np.ndarray) -> np.ndarray:
        """Points of the scrambled frame back in the original drawing's coordinates."""
        return ((np.asarray(points) - self.offset) / self.scale) @ self.rotation


def index_to_fraction(curve: np.ndarray, closed: bool, index: np.ndarray) -> np.ndarray:
    """Arc-length fraction of fractional point indices on a curve."""
    cum = arc_table(curve, closed)[1]
    knots = np.arange(len(cum), dtype=np.float64)
    return np.interp(index, knots, cum / cum[-1])


def scramble(
    drawing: Drawing,
    rng: np.random.Generator,
    *,
    resample: float = 0.7,
    counts: tuple[float, float] = (0.6, 1.6),
    turn_degrees: float = 30.0,
) -> Scrambled:
    """Shuffle, reverse, restart, resample (with probability ``resample``), move, scale and turn."""
    n = len(drawing.curves)
    order = rng.permutation(n)
    flipped = rng.random(n) < 0.5
    curves, index, closed, style = [], [], [], []
    for b, o in enumerate(order):
        pts, cl = drawing.curves[o], drawing.closed[o]
        p, cum = arc_table(pts, cl)
        knots = np.arange(len(cum), dtype=np.float64)
        m = len(pts)
        resampled = rng.random() < resample
        if resampled:
            m = max(3 if cl else 2, int(round(m * rng.uniform(*counts))))
            s = (np.arange(m) + rng.uniform(-0.3, 0.3, m) * (np.arange(m) > 0)) / (m if cl else m - 1)
            s = np.sort(np.clip(s, 0.0, 1.0))
            if not cl:
                s[0], s[-1] = 0.0, 1.0
            s = np.interp(s * cum[-1], cum, knots)
        else:
            s = knots[:m].copy()
        if cl:
            start = rng.uniform(0, len(pts)) if resampled else float(rng.integers(len(pts)))
            s = np.mod(s + start, len(pts))
            s = np.roll(np.sort(s), -int(rng.integers(m)))
        if flipped[b]:
            s = s[::-1]
        xy = np.column_stack([np.interp(s, knots, p[:, 0]), np.interp(s, knots, p[:, 1])])
        curves.append(xy)
        index.append(s)
        closed.append(cl)
        style.append(drawing.style[o])
    theta = np.radians(rng.uniform(-turn_degrees, turn_degrees))
    rotation = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    scale = float(rng.uniform(0.5, 2.0))
    offset = rng.uniform(-200.0, 200.0, 2)
    moved = [scale * c @ rotation.T + offset for c in curves]
    return Scrambled(
        Drawing(moved, closed=closed, style=style), order, flipped, index, scale, rotation, offset, drawing
    )


def input_index(points: np.ndarray, curve: np.ndarray, closed: bool, index: np.ndarray, size: int) -> np.ndarray:
    """Fractional original point index of points lying on a scrambled input curve (nearest segment)."""
    a = curve
    b = np.roll(curve, -1, axis=0) if closed else curve[1:]
    a = a if closed else curve[:-1]
    ia = index if closed else index[:-1]
    ib = np.roll(index, -1) if closed else index[1:]
    if closed:  # a segment crossing the original start: unwrap its end index
        step = np.mod(ib - ia, size)
        back = np.mod(ia - ib, size)
        ib = np.where(step <= back, ia + step, ia - back)
    d = b - a
    dd = np.maximum((d**2).sum(axis=1), 1e-300)
    t = np.clip(((points[:, None, :] - a[None]) * d[None]).sum(axis=2) / dd[None], 0.0, 1.0)
    near = a[None] + t[..., None] * d[None]
    dist = ((points[:, None, :] - near) ** 2).sum(axis=2)
    seg = np.argmin(dist, axis=1)
    tt = t[np.arange(len(points)), seg]
    out = ia[seg] + tt * (ib[seg] - ia[seg])
    return np.mod(out, size) if closed else out


@dataclass
class Score:
    """How a correspondence of scrambled drawings compares with the original registration."""

    right: int  # (drawing, curve) pairs other than the reference's matched right, in the right direction
    total: int  # such pairs in the original set
    errors: np.ndarray  # per output point of right curves (other drawings): arc distance / curve length
    original_curve: list[int]  # original curve of each output curve (the reference's)
    pairs: list[PairVerdict] = field(default_factory=list)  # every (drawing, output curve) pair but the reference's


@dataclass
class PairVerdict:
    """One output curve in one drawing other than the reference: matched right, and how far off its points are."""

    drawing: int
    curve: int  # output curve
    right: bool  # the true partner curve, in the true direction
    errors: np.ndarray  # per output point (right pairs only; empty when wrong): arc distance / curve length


def score(c: Correspondence, scrambled: list[Scrambled]) -> Score:
    """Curves matched right and the correspondence error along them (see module docstring)."""
    ref = c.reference
    sr = scrambled[ref]
    n_orig = len(sr.original.curves)
    pairs, orig_of = [], []
    for j in range(len(c.curve_map[ref])):
        b_ref = c.curve_map[ref][j]
        o = int(sr.order[b_ref])
        orig_of.append(o)
        closed = sr.original.closed[o]
        dir_ref = bool(sr.flipped[b_ref]) != bool(c.reversed[ref][j])
        size = len(sr.original.curves[o])
        s_ref = input_index(c.drawings[ref].curves[j], sr.drawing.curves[b_ref], closed, sr.index[b_ref], size)
        for k, sk in enumerate(scrambled):
            if k == ref:
                continue
            b = c.curve_map[k][j]
            if int(sk.order[b]) != o or (bool(sk.flipped[b]) != bool(c.reversed[k][j])) != dir_ref:
                pairs.append(PairVerdict(k, j, False, np.zeros(0)))
                continue
            s_k = input_index(c.drawings[k].curves[j], sk.drawing.curves[b], closed, sk.index[b], size)
            orig = sk.original.curves[o]
            got = index_to_fraction(orig, closed, s_k)
            want = index_to_fraction(orig, closed, s_ref)
            e = np.abs(got - want)
            pairs.append(PairVerdict(k, j, True, np.minimum(e, 1.0 - e) if closed else e))
    total = n_orig * (len(scrambled) - 1)
    errors = [p.errors for p in pairs if p.right]
    right = sum(p.right for p in pairs)
    return Score(right, total, np.concatenate(errors) if errors else np.zeros(0), orig_of, pairs)
