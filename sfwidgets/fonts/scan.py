"""Finding the glyphs of a font whose family is worth authoring.

Most blends of a glyph's masters are legal everywhere (nothing to author) or illegal
everywhere; a family is worth authoring when its legal region is non-trivial. ``scan_glyphs``
draws every glyph at the given master locations, keeps those whose masters are point-compatible
and all legal under ``glyph_rule``, and estimates the illegal share of their blends (uniform over
the simplex of masters) in two passes: a coarse one (a few random blends per glyph, tested in one
vectorised batch), then a finer one only for the glyphs whose coarse sample had both legal and
illegal blends. Hits (illegal share within [low, high]) are ranked by how close to half their
illegal share is. A glyph whose illegal region is small can pass the coarse pass unseen: raise
``coarse`` to miss fewer.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..checks import ArgumentError, check_float, check_int, check_mapping_list, check_seed
from ..geometry.drawing import Drawing
from ..geometry.svg_write import strip_svg
from .legality import glyph_rule
from .outlines import GLYPH_STYLE, check_location, control_points, flatten_contour, glyph_name
from .sources import open_font
from .substitution import shown_glyph


@dataclass(frozen=True)
class ScanHit:
    """A glyph worth authoring: its masters, the illegal share of its blends and sample blends."""

    glyph: str
    shown: tuple[str, ...]
    illegal_share: float
    samples: int
    masters: list[Drawing] = field(repr=False)
    blends: list[Drawing] = field(repr=False)
    blends_legal: tuple[bool, ...] = field(repr=False)

    def preview_drawings(self) -> tuple[list[Drawing], list[str], list[bool | None]]:
        """(drawings y-down for display, labels, legality or None for masters): the masters,
        then the sample blends; ``sf.figures.strip(*...)``-ready (labels, legal)."""
        flip = np.array([1.0, -1.0])
        drawings = [d.with_points(d.points * flip) for d in self.masters + self.blends]
        labels = [f"master {m}" for m in range(len(self.masters))]
        labels += ["legal" if ok else "illegal" for ok in self.blends_legal]
        return drawings, labels, [None] * len(self.masters) + list(self.blends_legal)

    def preview(self, cell: float = 96.0) -> str:
        """One SVG strip: the masters, then legal and illegal sample blends, labelled."""
        drawings, labels, _ = self.preview_drawings()
        return strip_svg(drawings, cell=cell, labels=labels)

    def _repr_svg_(self) -> str:
        return self.preview()


def _glyph_points(font, name, locs, samples_per_segment):
    """(masters as a (m, N, 2) array, counts, shown names) or None when not drawable/compatible."""
    shown = tuple(shown_glyph(font, name, loc) for loc in locs)
    stacks, counts = [], None
    for g, loc in zip(shown, locs):
        contours = control_points(font, g, loc)
        if not contours:
            return None
        curves = [flatten_contour(p, on, samples_per_segment) for p, on in contours]
        c = [len(x) for x in curves]
        if counts is None:
            counts = c
        elif c != counts or min(c) < 3:
            return None
        stacks.append(np.concatenate(curves))
    return np.stack(stacks), counts, shown


def sample_legality(rule, stack: np.ndarray, rng: np.random.Generator, coarse: int, fine: int):
    """(blends (k, N, 2), legality (k,)) of random blends of the masters ``stack`` (m, N, 2), or
    None when a master is illegal or the ``coarse`` first blends are all legal or all illegal
    (then the ``fine`` more are not drawn)."""
    if not rule.check_batch(stack).all():
        return None
    alpha = np.ones(len(stack))
    w = rng.dirichlet(alpha, coarse)
    legal = rule.check_batch(np.einsum("km,mnd->knd", w, stack))
    if legal.all() or not legal.any():
        return None
    w = np.vstack([w, rng.dirichlet(alpha, fine)])
    blends = np.einsum("km,mnd->knd", w, stack)
    return blends, np.concatenate([legal, rule.check_batch(blends[coarse:])])


def scan_glyphs(
    font,
    locations: Sequence[Mapping[str, float]],
    glyphs: Sequence[str] | None = None,
    *,
    coarse: int = 12,
    fine: int = 96,
    low: float = 0.1,
    high: float = 0.9,
    designed: bool = True,
    samples_per_segment: int = 4,
    seed: int = 0,
    top: int | None = None,
    progress: bool = True,
) -> list[ScanHit]:
    """Glyphs of ``font`` whose blends over ``locations`` have an illegal share in [low, high]
    while every master is legal, best first (see the module docstring).

    ``glyphs``: names or characters to scan (default: every glyph of the font). ``coarse`` /
    ``fine``: random blends per glyph in the first and second pass. ``designed``: the rule of
    ``glyph_rule`` (the first master's overlaps taken as designed). ``progress``: a tqdm bar.
    """
    loaded = open_font(font)
    locs = [
        check_location(loaded, loc, f"locations[{m}]")
        for m, loc in enumerate(check_mapping_list("locations", locations))
    ]
    if len(locs) < 2:
        raise ArgumentError(f"locations must name at least 2 masters to blend, got {len(locs)}")
    coarse = check_int("coarse", coarse, minimum=1)
    fine = check_int("fine", fine, minimum=1)
    low = check_float("low", low, 0.0, 1.0)
    high = check_float("high", high, low, 1.0)
    n_samples = check_int("samples_per_segment", samples_per_segment, minimum=1)
    rng = np.random.default_rng(check_seed("seed", seed))
    names = (
        list(loaded.ttfont.getGlyphOrder())
        if glyphs is None
        else [glyph_name(loaded, g, f"glyphs[{i}]") for i, g in enumerate(glyphs)]
    )
    iterator = names
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(names, desc="scanning glyphs", unit="glyph")
    hits = []
    for name in iterator:
        got = _glyph_points(loaded, name, locs, n_samples)
        if got is None:
            continue
        stack, counts, shown = got
        cuts = np.cumsum(counts)[:-1]
        masters = [Drawing(np.split(s, cuts), closed=True, style=[dict(GLYPH_STYLE) for _ in counts]) for s in stack]
        rule = glyph_rule(masters, designed=designed)
        found = sample_legality(rule, stack, rng, coarse, fine)
        if found is None:
            continue
        blends, legal = found
        share = 1.0 - float(legal.mean())
        if not low <= share <= high:
            continue
        picks = [*np.flatnonzero(legal)[:2], *np.flatnonzero(~legal)[:3]]
        hits.append(
            ScanHit(
                name,
                shown,
                share,
                len(legal),
                masters,
                [masters[0].with_points(blends[k]) for k in picks],
                tuple(bool(legal[k]) for k in picks),
            )
        )
    order = {n: i for i, n in enumerate(names)}
    hits.sort(key=lambda h: (abs(h.illegal_share - 0.5), order[h.glyph]))
    return hits[:top] if top is not None else hits
