"""Registration: give drawings the same topology and corresponding points.

Kovar & Gleicher ("Interpolation space") assume registered drawings and describe the interface they
used: the author gives sparse point correspondences, then points are added evenly so
that corresponding segments hold the same number of points. :func:`register` does that:
curves are resampled evenly by arc length, separately between anchors, and closed
curves without anchors are turned and started to match drawing 0.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np

from ..checks import is_int
from .drawing import Drawing

__all__ = ["register", "check_registered", "RegistrationError"]


class RegistrationError(ValueError):
    """Drawings cannot be (or are not) registered; the message names drawing and curve."""


def check_registered(drawings: Sequence[Drawing]) -> None:
    """Raise :class:`RegistrationError` unless all drawings share curve count, closed flags and point counts."""
    drawings = _as_drawings(drawings)
    _check_curves(drawings)
    first = drawings[0]
    for k, d in enumerate(drawings[1:], start=1):
        for c, (a, b) in enumerate(zip(d.counts, first.counts)):
            if a != b:
                raise RegistrationError(f"drawing {k}, curve {c} has {a} points, drawing 0 has {b}")


def register(
    drawings: Sequence[Drawing], points_per_curve=None, anchors=None, align_closed: bool | None = None
) -> list[Drawing]:
    """Registered copies of ``drawings`` (same point count per curve, corresponding points).

    Parameters
    ----------
    drawings : the drawings; all need the same number of curves and closed flags.
    points_per_curve : None (per curve, the largest point count among the drawings), an
        int for every curve, or a list with one int per curve.
    anchors : sparse correspondences ``[(curve_index, [i_0, ..., i_{n-1}]), ...]`` where
        ``i_k`` locates the anchor on that curve in drawing k: an int is a point index, a
        float in [0, 1) a fraction of the curve's arc length. Every anchor lands on the
        same point index in every output, at exactly its given position; the curve between
        consecutive anchors is resampled evenly, each piece getting a point count by its
        mean share of the arc length (at least one). On a closed curve the first anchor
        listed is the start point (with one or two anchors, the direction of travel of
        drawing k is the one closer to drawing 0 when ``align_closed``; with three or more
        the anchors fix it); on an open curve the end points are implicit anchors.
    align_closed : turn (reverse) and cyclically shift each closed curve without anchors
        so that its L2 distance to drawing 0's curve is smallest. None (default): only the
        closed curves that had to be resampled; True: every closed curve; False: none.

    A curve whose point counts already agree is kept unchanged when ``points_per_curve``
    is None and it has no anchors (its correspondence is the artist's), so registered
    input comes back as it was. Every output keeps its own styles.
    """
    drawings = _as_drawings(drawings)
    _check_curves(drawings)
    n_curves = len(drawings[0].curves)
    counts = _requested_counts(points_per_curve, n_curves)
    by_curve = _parse_anchors(anchors, drawings)

    out: list[list] = [[None] * n_curves for _ in drawings]
    for c in range(n_curves):
        curves = [d.curves[c] for d in drawings]
        closed = drawings[0].closed[c]
        if c in by_curve:
            new = _register_anchored(curves, closed, by_curve[c], counts[c], c, align_closed is not False)
        else:
            same = all(len(cv) == len(curves[0]) for cv in curves)
            kept = counts[c] is None and same
            if kept:
                new = [cv.copy() for cv in curves]
            else:
                n = counts[c] if counts[c] is not None else max(len(cv) for cv in curves)
                new = [resample_arc(*arc_table(cv, closed), _even(cv, closed, n)) for cv in curves]
            if closed and (align_closed or (align_closed is None and not kept)):
                new = [new[0]] + [_align_cyclic(new[0], b) for b in new[1:]]
        for k in range(len(drawings)):
            out[k][c] = new[k]
    return [Drawing(out[k], closed=d.closed, style=d.style) for k, d in enumerate(drawings)]


# ---------------------------------------------------------------------- checks
def _as_drawings(drawings) -> list[Drawing]:
    drawings = list(drawings)
    if not drawings:
        raise RegistrationError("no drawings given")
    for k, d in enumerate(drawings):
        if not isinstance(d, Drawing):
            raise RegistrationError(f"drawing {k} is a {type(d).__name__}, not a Drawing")
    return drawings


def _check_curves(drawings: list[Drawing]) -> None:
    first = drawings[0]
    for k, d in enumerate(drawings[1:], start=1):
        if len(d.curves) != len(first.curves):
            raise RegistrationError(f"drawing {k} has {len(d.curves)} curves, drawing 0 has {len(first.curves)}")
        for c, (a, b) in enumerate(zip(d.closed, first.closed)):
            if a != b:
                raise RegistrationError(f"drawing {k}, curve {c} is {_word(a)}, in drawing 0 it is {_word(b)}")


def _word(closed: bool) -> str:
    return "closed" if closed else "open"


def _requested_counts(points_per_curve, n_curves: int) -> list:
    def valid(v, where):
        if not is_int(v) or v < 1:
            raise RegistrationError(f"points_per_curve{where} must be a positive int, got {v!r}")
        return int(v)

    if points_per_curve is None:
        return [None] * n_curves
    if is_int(points_per_curve):
        return [valid(points_per_curve, "")] * n_curves
    try:
        values = list(points_per_curve)
    except TypeError:
        valid(points_per_curve, "")
        raise
    if len(values) != n_curves:
        raise RegistrationError(f"points_per_curve has {len(values)} entries for {n_curves} curves")
    return [valid(v, f"[{c}]") for c, v in enumerate(values)]


def _parse_anchors(anchors, drawings) -> dict[int, list[tuple[int, list]]]:
    """{curve: [(number in the anchors list, entries per drawing)]}, entries checked for type and range."""
    result: dict[int, list] = {}
    if anchors is None:
        return result
    n_d, n_c = len(drawings), len(drawings[0].curves)
    for a, item in enumerate(anchors):
        try:
            curve, entries = item
            entries = list(entries)
        except (TypeError, ValueError):
            raise RegistrationError(
                f"anchors[{a}] must be a pair (curve_index, [one entry per drawing]), got {item!r}"
            ) from None
        if not is_int(curve) or not 0 <= curve < n_c:
            raise RegistrationError(f"anchors[{a}]: curve index {curve!r} is out of range (0..{n_c - 1})")
        curve = int(curve)
        if len(entries) != n_d:
            raise RegistrationError(f"anchors[{a}] (curve {curve}) has {len(entries)} entries for {n_d} drawings")
        for k, v in enumerate(entries):
            size = len(drawings[k].curves[curve])
            where = f"anchors[{a}] (curve {curve}), drawing {k}"
            if isinstance(v, bool):
                raise RegistrationError(f"{where}: expected a point index or an arc-length fraction, got {v!r}")
            if is_int(v):
                if not 0 <= v < size:
                    raise RegistrationError(f"{where}: point index {v} is out of range (the curve has {size} points)")
            elif isinstance(v, numbers.Real):
                if not 0.0 <= float(v) < 1.0:
                    raise RegistrationError(f"{where}: arc-length fraction {v!r} is outside [0, 1)")
            else:
                raise RegistrationError(f"{where}: expected a point index or an arc-length fraction, got {v!r}")
        result.setdefault(curve, []).append((a, entries))
    return result


# ---------------------------------------------------------------------- arc length
def arc_table(points: np.ndarray, closed: bool) -> tuple[np.ndarray, np.ndarray]:
    """Polyline vertices (closing point appended for closed curves) and their arc-length positions."""
    p = np.vstack([points, points[:1]]) if closed and len(points) > 1 else points
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
    return p, np.concatenate([[0.0], np.cumsum(steps)])


def resample_arc(p: np.ndarray, cum: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points at arc-length positions s (np.interp over the cumulative length)."""
    keep = np.ones(len(cum), dtype=bool)
    keep[1:] = np.diff(cum) > 0  # zero-length steps would give np.interp 0/0 slopes
    p, cum = p[keep], cum[keep]
    if len(cum) == 1:
        return np.repeat(p, len(s), axis=0)
    return np.column_stack([np.interp(s, cum, p[:, 0]), np.interp(s, cum, p[:, 1])])


def _even(points: np.ndarray, closed: bool, n: int) -> np.ndarray:
    length = arc_table(points, closed)[1][-1]
    return length * np.arange(n) / n if closed else np.linspace(0.0, length, n)


def reverse_closed(points: np.ndarray) -> np.ndarray:
    """The same closed curve travelled the other way from the same start point."""
    return np.roll(points[::-1], 1, axis=0)


def _reverse_entry(entry, size: int):
    if is_int(entry):
        return (size - int(entry)) % size
    return (1.0 - float(entry)) % 1.0


# ---------------------------------------------------------------------- anchored curves
class _Layout:
    """One drawing's curve (possibly reversed) with its anchors in travel order."""

    def __init__(self, points, closed, entries):
        self.points, self.closed = points, closed
        self.table = arc_table(points, closed)
        self.length = float(self.table[1][-1])
        cum = self.table[1]
        self.s = np.array([cum[int(v)] if is_int(v) else float(v) * self.length for v in entries], dtype=np.float64)
        # Anchor points exactly: a point index gives the point itself, a fraction its interpolation.
        exact = resample_arc(*self.table, self.s)
        ints = [j for j, v in enumerate(entries) if is_int(v)]
        exact[ints] = points[[int(entries[j]) for j in ints]]
        self.exact = exact

    def relative(self) -> np.ndarray:
        """Closed curves: anchor positions measured from the first anchor along the travel direction."""
        if self.length == 0:
            return np.zeros_like(self.s)
        return np.mod(self.s - self.s[0], self.length)

    def bounds(self) -> np.ndarray:
        """Segment boundaries (arc-length positions): open 0, anchors, L; closed anchors, first + L."""
        if self.closed:
            return self.s[0] + np.concatenate([self.relative(), [self.length]])
        return np.concatenate([[0.0], self.s, [self.length]])

    def sample(self, m: np.ndarray) -> np.ndarray:
        pos = _segment_positions(self.bounds(), m)
        if self.closed:
            pos = np.where(pos >= self.length, pos - self.length, pos)
        else:
            pos = np.append(pos, self.length)
        out = resample_arc(*self.table, pos)
        starts = np.cumsum(m) - m
        out[starts if self.closed else starts[1:]] = self.exact
        return out


def _register_anchored(curves, closed, anchors, count, c, align_closed) -> list[np.ndarray]:
    n_d = len(curves)
    explicit = count is not None
    if not explicit:
        count = max(len(cv) for cv in curves)
    numbers_ = [a for a, _ in anchors]
    entries = [[e[k] for _, e in anchors] for k in range(n_d)]  # entries[k][j]

    if not closed:
        layouts = [_Layout(curves[k], False, entries[k]) for k in range(n_d)]
        pos = np.array([lay.s for lay in layouts]).T  # (K, n_d)
        ends = np.array([lay.length for lay in layouts])
        # End points are implicit anchors: drop anchors sitting on the same end in every drawing.
        keep = ~(np.all(pos == 0, axis=1) | np.all(pos == ends, axis=1))
        order = [j for j in np.argsort(pos[:, 0], kind="stable") if keep[j]]
        numbers_ = [numbers_[j] for j in order]
        entries = [[entries[k][j] for j in order] for k in range(n_d)]
        layouts = [_Layout(curves[k], False, entries[k]) for k in range(n_d)]
        _check_open_order(np.array([lay.s for lay in layouts]).T, numbers_, c)
        m = _share(layouts, count, explicit, c)
        return [lay.sample(m) for lay in layouts]

    # Closed: the first anchor listed is the start; the others follow in drawing 0's travel order.
    rel0 = _Layout(curves[0], True, entries[0]).relative()
    order = [0] + [int(j) + 1 for j in np.argsort(rel0[1:], kind="stable")]
    numbers_ = [numbers_[j] for j in order]
    entries = [[entries[k][j] for j in order] for k in range(n_d)]
    for i in range(1, len(order)):
        if rel0[order[i]] == rel0[order[i - 1]]:
            raise RegistrationError(
                f"curve {c}: anchors[{numbers_[i - 1]}] and anchors[{numbers_[i]}] are at the same place in drawing 0"
            )
    options = [[_Layout(curves[0], True, entries[0])]]
    for k in range(1, n_d):
        size = len(curves[k])
        both = [
            _Layout(curves[k], True, entries[k]),
            _Layout(reverse_closed(curves[k]), True, [_reverse_entry(v, size) for v in entries[k]]),
        ]
        ok = [lay for lay in both if len(order) < 2 or np.all(np.diff(lay.relative()) > 0)]
        if not ok and np.any(np.diff(both[0].relative()) == 0):
            meet = int(np.argmax(np.diff(both[0].relative()) == 0)) + 1
            raise RegistrationError(
                f"curve {c}: anchors[{numbers_[meet - 1]}] and anchors[{numbers_[meet]}] are at the same place "
                f"in drawing {k}"
            )
        if not ok:
            # the first break of drawing 0's order going each way round
            forward, backward = (int(np.argmin(np.diff(lay.relative()) > 0)) + 1 for lay in both)
            raise RegistrationError(
                f"curve {c}, drawing {k}: anchors are out of order along the curve in both directions of "
                f"travel (one way anchors[{numbers_[forward]}] does not follow anchors[{numbers_[forward - 1]}], "
                f"the other way anchors[{numbers_[backward]}] does not follow anchors[{numbers_[backward - 1]}])"
            )
        options.append(ok)
    # One or two anchors leave the direction open: pick the one closer to drawing 0.
    m0 = _share([options[0][0]], count, explicit, c)
    ref = options[0][0].sample(m0)
    layouts = [options[0][0]]
    for k in range(1, n_d):
        if len(options[k]) > 1 and align_closed:
            dist = [float(np.sum((lay.sample(m0) - ref) ** 2)) for lay in options[k]]
            layouts.append(options[k][int(np.argmin(dist))])
        else:
            layouts.append(options[k][0])
    m = _share(layouts, count, explicit, c)
    return [lay.sample(m) for lay in layouts]


def _check_open_order(pos: np.ndarray, numbers_, c) -> None:
    """pos: (K, n_d) anchor positions sorted by drawing 0; each drawing must have them strictly increasing."""
    for j in range(1, len(pos)):
        if pos[j, 0] == pos[j - 1, 0]:
            raise RegistrationError(
                f"curve {c}: anchors[{numbers_[j - 1]}] and anchors[{numbers_[j]}] are at the same place in drawing 0"
            )
        meet = np.nonzero(pos[j] == pos[j - 1])[0]
        if len(meet):
            raise RegistrationError(
                f"curve {c}: anchors[{numbers_[j - 1]}] and anchors[{numbers_[j]}] are at the same place "
                f"in drawing {int(meet[0])}"
            )
        bad = np.nonzero(pos[j] < pos[j - 1])[0]
        if len(bad):
            raise RegistrationError(
                f"curve {c}, drawing {int(bad[0])}: anchors are out of order along the curve "
                f"(anchors[{numbers_[j]}] is not after anchors[{numbers_[j - 1]}] there, "
                "but it is in drawing 0)"
            )


def _segment_positions(bounds: np.ndarray, m: np.ndarray) -> np.ndarray:
    """m[j] evenly spaced positions from bounds[j] (included) towards bounds[j + 1] (excluded)."""
    starts = np.repeat(bounds[:-1], m)
    widths = np.repeat(np.diff(bounds), m)
    offsets = np.arange(int(m.sum())) - np.repeat(np.cumsum(m) - m, m)
    return starts + widths * offsets / np.repeat(m, m)


def _share(layouts, count: int, explicit: bool, c: int) -> np.ndarray:
    """Points per segment by the segments' mean arc-length share over the drawings, at least one each."""
    closed = layouts[0].closed
    n_anchors = len(layouts[0].s)
    n_seg = n_anchors if closed else n_anchors + 1
    needed = n_seg if closed else n_seg + 1
    if count < needed:
        if explicit:
            raise RegistrationError(
                f"curve {c}: {count} points are too few for {n_anchors} anchors on an "
                f"{_word(closed)} curve (it needs at least {needed})"
            )
        count = needed
    total = count if closed else count - 1  # an open curve's end point comes after the segments
    shares = []
    for lay in layouts:
        seg = np.diff(lay.bounds())
        shares.append(seg / lay.length if lay.length > 0 else np.full(n_seg, 1.0 / n_seg))
    ideal = total * np.mean(shares, axis=0)
    m = np.maximum(np.floor(ideal).astype(np.int64), 1)
    while m.sum() < total:  # at most n_seg rounds: hand out what flooring left over
        m[np.argmax(ideal - m)] += 1
    while m.sum() > total:  # the minimum of one point per segment took too many
        m[np.argmax(np.where(m > 1, m - ideal, -np.inf))] -= 1
    return m


# ---------------------------------------------------------------------- closed-curve alignment
def _align_cyclic(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """b reversed and/or cyclically shifted to be closest to a in L2 (all shifts at once by FFT)."""
    n = len(a)
    if n != len(b) or n < 2:
        return b
    fa = np.conj(np.fft.rfft(a, axis=0))
    best: tuple | None = None
    for cand in (b, reverse_closed(b)):
        # corr[r] = sum_i a_i . cand_{i + r}; the distance is |a|^2 + |b|^2 - 2 corr[r].
        corr = np.fft.irfft(fa * np.fft.rfft(cand, axis=0), n=n, axis=0).sum(axis=1)
        r = int(np.argmax(corr))
        if best is None or corr[r] > best[0]:
            best = (corr[r], np.roll(cand, -r, axis=0))
    assert best is not None  # both candidates were scored
    chosen = best[1]
    # FFT rounding must not move a curve that is already aligned.
    if np.sum((b - a) ** 2) <= np.sum((chosen - a) ** 2) * (1 + 1e-9) + 1e-300:
        return b
    return chosen
