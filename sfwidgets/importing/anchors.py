"""Anchors: sparse point correspondences, stored against file curves, shown in arranged coordinates.

An `Anchor` keeps, per drawing (by source uid), the file curve and the entry along it, so that
flipping or restarting a curve keeps it on the same points. `anchor_views` gives every anchor
as the session shows it (one position and one arranged entry per drawing), `usable_anchors`
those that :func:`sfwidgets.register` can use, `anchor_issues` why the others are not used.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .report import Issue, quoted
from .sources import Source


@dataclass
class Anchor:
    """One anchor: its id and, per source uid, (file curve, entry along the file curve)."""

    id: int
    at: dict[int, tuple[int, int | float]]


def anchor_views(anchors: Sequence[Anchor], sources: Sequence[Source]) -> list[dict]:
    """Every anchor in arranged coordinates: {"id", "label", "curve", "positions", "points"}.

    ``points`` has one entry per drawing (None where the anchor has no usable point);
    ``curve`` is None when the points are not on one position (then the anchor is not used).
    """
    out = []
    for i, a in enumerate(anchors):
        positions, entries = [], []
        for src in sources:
            hit = a.at.get(src.uid)
            if src.drawing is None or hit is None or hit[0] not in src.order:
                positions.append(None)
                entries.append(None)
                continue
            c, e = hit
            positions.append(src.order.index(c))
            entries.append(src.to_arranged(c, e))
        same = len(set(positions)) == 1 and positions[0] is not None
        out.append(
            {
                "id": a.id,
                "label": i + 1,
                "curve": positions[0] if same else None,
                "positions": positions,
                "points": entries,
            }
        )
    return out


def usable_anchors(views: Sequence[dict]) -> tuple[list, list[int]]:
    """The anchors of `anchor_views` that can be used, in :func:`sfwidgets.register`'s format, and their ids."""
    pairs, ids = [], []
    for a in views:
        if a["curve"] is not None and all(e is not None for e in a["points"]):
            pairs.append((a["curve"], list(a["points"])))
            ids.append(a["id"])
    return pairs, ids


def anchor_issues(views: Sequence[dict], anchors: Sequence[Anchor], sources: Sequence[Source]) -> list[Issue]:
    """Why an anchor is not used (its curve left out, a drawing added after it, curves reordered)."""
    issues = []
    for a in views:
        label = a["label"]
        missing = [sources[k].name for k, e in enumerate(a["points"]) if e is None and sources[k].drawing is not None]
        raw = anchors[label - 1].at
        left = [s.name for s in sources if s.drawing is not None and s.uid in raw and raw[s.uid][0] not in s.order]
        if left:
            issues.append(
                Issue(
                    "warning",
                    f"Anchor {label} is on a curve that is left out of "
                    f"{', '.join(map(quoted, left))}, so it is not used. Delete it or use "
                    "that curve again.",
                )
            )
        elif missing:
            issues.append(
                Issue(
                    "warning",
                    f"Anchor {label} has no point in {', '.join(map(quoted, missing))} "
                    "(the drawing came after the anchor), so it is not used. Delete it "
                    "and place it again.",
                )
            )
        elif a["curve"] is None:
            where = [f"curve {p + 1} in {quoted(s.name)}" for p, s in zip(a["positions"], sources) if p is not None]
            issues.append(
                Issue(
                    "warning",
                    f"Anchor {label} is on {' but on '.join(where)}: the curves were "
                    "reordered after it was placed, so it is not used. Delete it and "
                    "place it again.",
                )
            )
    return issues


def anchor_points(sources: Sequence[Source], registered, pairs, ids) -> dict[int, int]:
    """Point index of every usable anchor in the registered drawings (checked in every drawing)."""
    found = {}
    offsets = registered[0].offsets
    for (c, entries), aid in zip(pairs, ids):
        targets = np.array([src.point_on(c, e) for src, e in zip(sources, entries)])  # (n_d, 2)
        curves = np.stack([d.curves[c] for d in registered])  # (n_d, m, 2)
        dist = np.linalg.norm(curves - targets[:, None, :], axis=2).max(axis=0)
        j = int(np.argmin(dist))
        scale = max(1.0, float(np.abs(curves).max()))
        if dist[j] <= 1e-9 * scale:
            found[aid] = int(offsets[c] + j)
    return found
