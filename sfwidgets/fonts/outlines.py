"""Glyph outlines at variable-font locations, as drawings.

A variable font's masters are point-compatible, so one glyph drawn at several axis locations
gives drawings that correspond point for point. ``glyph_masters`` flattens the TrueType
quadratic outlines with a fixed number of samples per segment (the same parameters at every
location, so the correspondence survives flattening). At each location the glyph is the one the
font's layout shows there (GSUB FeatureVariations, ``substitution.py``); where that changes the
glyph's structure the masters are refused with the way on (``glyph_outlines`` and
``sf.register``).

Coordinates stay in font units with y up, as in the font.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..checks import (
    ArgumentError,
    ArgumentKeyError,
    ArgumentTypeError,
    check_float,
    check_int,
    check_key,
    check_mapping_list,
)
from ..geometry.drawing import Drawing
from .sources import LoadedFont, fonttools, open_font
from .substitution import axes_of, normalized_location, shown_glyph

GLYPH_STYLE = {"stroke": "#1f2a44", "fill": "#3b4a6b", "stroke-width": 4.0}
#: glyph sets kept per font (one per location asked for)
GLYPHSET_CACHE = 64


class IncompatibleGlyphError(ArgumentError):
    """A glyph's outlines differ in structure (contour or point counts) between locations."""


def flatten_contour(points: np.ndarray, on_curve: np.ndarray, samples_per_segment: int = 8) -> np.ndarray:
    """Closed polyline of one TrueType contour (quadratic, implied on-curve midpoints).

    Walked from the first on-curve point: a line segment contributes its start point,
    a quadratic segment contributes ``samples_per_segment`` points at t = 0, 1/n, ...,
    (n-1)/n. The last point is not repeated.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    on = np.asarray(on_curve, dtype=bool).reshape(-1)
    if len(pts) != len(on):
        raise ValueError(f"{len(pts)} points but {len(on)} on-curve flags")
    if len(pts) == 0:
        raise ValueError("empty contour")
    if samples_per_segment < 1:
        raise ValueError(f"samples_per_segment must be at least 1, got {samples_per_segment}")
    if not on.any():
        # All off-curve: the contour starts at the implied midpoint of the last and first points.
        pts = np.vstack([(pts[-1] + pts[0]) / 2.0, pts])
        on = np.concatenate([[True], on])
    start = int(np.argmax(on))
    pts, on = np.roll(pts, -start, axis=0), np.roll(on, -start)
    # Insert the implied on-curve midpoint between every two consecutive off-curve points.
    need_mid = np.flatnonzero(~on & np.roll(~on, -1))
    mids = (pts[need_mid] + np.roll(pts, -1, axis=0)[need_mid]) / 2.0
    seq = np.insert(pts, need_mid + 1, mids, axis=0)
    seq_on = np.insert(on, need_mid + 1, True)
    # Now every off-curve point sits between two on-curve points (cyclically).
    n = len(seq)
    idx_on = np.flatnonzero(seq_on)
    nxt = (idx_on + 1) % n
    is_quad = ~seq_on[nxt]
    p0 = seq[idx_on]
    p1 = seq[nxt]
    p2 = seq[(idx_on + 2) % n]
    t = np.arange(samples_per_segment) / samples_per_segment
    a, b, c = (1 - t) ** 2, 2 * (1 - t) * t, t**2
    quad = a[None, :, None] * p0[:, None] + b[None, :, None] * p1[:, None] + c[None, :, None] * p2[:, None]
    # A line contributes its start point: the quadratic's t = 0 sample, which is p0 exactly.
    keep = is_quad[:, None] | (np.arange(samples_per_segment) == 0)[None, :]
    return quad[keep]


def glyph_name(font: LoadedFont, glyph, name: str = "glyph") -> str:
    """The glyph name of ``glyph``: a glyph name of the font, or one character its cmap maps."""
    if not isinstance(glyph, str) or not glyph:
        raise ArgumentTypeError(f"{name} must be a glyph name or one character (a non-empty str), got {glyph!r}")
    order = font.memo("glyph_names", lambda: set(font.ttfont.getGlyphOrder()))
    if glyph in order:
        return glyph
    cmap = font.memo("cmap", lambda: font.ttfont.getBestCmap() or {})
    if len(glyph) == 1 and ord(glyph) in cmap:
        return cmap[ord(glyph)]
    sample = ", ".join(repr(g) for g in font.ttfont.getGlyphOrder()[1:7])
    raise ArgumentKeyError(
        f"{name} {glyph!r} is neither a glyph name nor a character of this font "
        f"({len(order):,} glyphs, e.g. {sample}; characters: {len(cmap):,} mapped)"
    )


def check_location(font: LoadedFont, location, name: str = "location") -> dict[str, float]:
    """A location as {axis tag: float in the axis' range}; unknown tags, non-numbers and values
    outside the font's range are refused by name."""
    if location is None:
        return {}
    if not isinstance(location, Mapping):
        raise ArgumentTypeError(
            f"{name} must be a dict of axis values, got {location!r} of type {type(location).__name__}"
        )
    axes = axes_of(font)
    out = {}
    for tag, value in location.items():
        check_key(f"{name}: axis", tag, axes, "an axis of this font")
        lo, _, hi = axes[tag]
        out[tag] = check_float(f"{name}[{tag!r}]", value, lo, hi)
    return out


def _glyphset(font: LoadedFont, location: dict[str, float]):
    """The glyph set at ``location``, at the normalised coordinates a shaper uses (F2Dot14)."""
    sets = font.memo("glyphsets", dict)
    norm = normalized_location(font, location) if axes_of(font) else {}
    key = tuple(sorted(norm.items()))
    if key not in sets:
        if len(sets) >= GLYPHSET_CACHE:
            sets.pop(next(iter(sets)))
        sets[key] = font.ttfont.getGlyphSet(location=norm, normalized=True) if norm else font.ttfont.getGlyphSet()
    return sets[key]


def control_points(font: LoadedFont, name: str, location: dict[str, float]) -> list[tuple[np.ndarray, np.ndarray]]:
    """TrueType contours of glyph ``name`` (no substitution) at a checked location."""
    if "glyf" not in font.ttfont:
        raise ArgumentError("only TrueType-flavoured fonts (glyf table, quadratic outlines) are supported")
    _, pen_cls = fonttools()
    glyphset = _glyphset(font, location)
    pen = pen_cls(glyphset)
    glyphset[name].drawPoints(pen)
    contours, current = [], []
    for op, args, _ in pen.value:
        if op == "beginPath":
            current = []
        elif op == "addPoint":
            (x, y), segment_type = args[0], args[1]
            current.append((x, y, segment_type is not None))
        elif op == "endPath":
            arr = np.array(current, dtype=np.float64).reshape(-1, 3)
            contours.append((arr[:, :2], arr[:, 2].astype(bool)))
    return contours


def glyph_control_points(font, glyph: str, location: Mapping[str, float] | None = None, substitute: bool = True):
    """TrueType contours of ``glyph`` at one location: list of ((n, 2) points, (n,) on-curve flags).

    ``font``: a path, an open ``TTFont``, bytes or a binary file-like object. ``substitute``:
    the glyph the font shows at that location (GSUB FeatureVariations), else the glyph itself.
    """
    loaded = open_font(font)
    loc = check_location(loaded, location)
    name = glyph_name(loaded, glyph)
    return control_points(loaded, shown_glyph(loaded, name, loc) if substitute else name, loc)


def _drawing(curves: list[np.ndarray], style: dict | None) -> Drawing:
    return Drawing(curves, closed=[True] * len(curves), style=[dict(style or GLYPH_STYLE) for _ in curves])


def glyph_outlines(
    font,
    glyph: str,
    locations: Sequence[Mapping[str, float]],
    samples_per_segment: int = 8,
    style: dict | None = None,
    substitute: bool = True,
) -> tuple[list[Drawing], list[str]]:
    """Flattened outlines of ``glyph`` at each location and the glyph names shown there, with
    no compatibility check: the drawings to give ``sf.register`` when ``glyph_masters`` refuses."""
    loaded = open_font(font)
    locs = [
        check_location(loaded, loc, f"locations[{m}]")
        for m, loc in enumerate(check_mapping_list("locations", locations))
    ]
    n = check_int("samples_per_segment", samples_per_segment, minimum=1)
    name = glyph_name(loaded, glyph)
    drawings, shown = [], []
    for loc in locs:
        g = shown_glyph(loaded, name, loc) if substitute else name
        contours = control_points(loaded, g, loc)
        if not contours:
            raise ArgumentError(
                f"glyph {glyph!r} ({g}) has no outline (a space or an empty glyph): there is nothing to draw; "
                "choose a glyph with contours"
            )
        drawings.append(_drawing([flatten_contour(p, on, n) for p, on in contours], style))
        shown.append(g)
    return drawings, shown


def glyph_masters(
    font,
    glyph: str,
    locations: Sequence[Mapping[str, float]],
    samples_per_segment: int = 8,
    style: dict | None = None,
    substitute: bool = True,
) -> list[Drawing]:
    """Point-compatible closed outlines of one glyph at several variable-font locations.

    ``font`` is a path, an open fontTools ``TTFont``, the font's bytes or a binary file-like
    object (opened once per process). ``glyph`` is a glyph name ("uni0079") or a character
    ("y"); ``locations`` is a non-empty list of dicts of user-space axis values (unset axes take
    their defaults). At each location the glyph is the one the font shows there (GSUB
    FeatureVariations; ``substitute=False`` keeps the glyph asked for). Font units, y up.
    Outlines that differ in structure between locations raise ``IncompatibleGlyphError``.
    """
    drawings, shown = glyph_outlines(font, glyph, locations, samples_per_segment, style, substitute)
    for m, d in enumerate(drawings[1:], start=1):
        if d.counts != drawings[0].counts:
            names = f"{shown[0]!r} at locations[0] and {shown[m]!r} at locations[{m}]"
            raise IncompatibleGlyphError(
                f"glyph {glyph!r}: the font shows {names}, with "
                f"{len(drawings[0].counts)} contours of {drawings[0].counts} points and {len(d.counts)} contours of "
                f"{d.counts} points: the outlines are not point-compatible. Take locations on one side of the "
                "switch, or corresponding drawings from sf.register(drawings) with drawings from "
                "sf.fonts.glyph_outlines(...) (it needs the same number of contours)"
            )
    return drawings
