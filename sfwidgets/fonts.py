"""Glyph outlines from variable fonts as registered drawings.

A variable font's masters are point-compatible, so one glyph drawn at several axis
locations gives drawings that correspond point for point. ``glyph_masters`` flattens
the TrueType quadratic outlines with a fixed number of samples per segment (the same
parameters at every location, so the correspondence survives flattening);
``load_glyph_family`` reads the families packaged in ``sfwidgets/data/fonts``.

Coordinates stay in font units with y up, as in the font and the packaged data.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from .geometry.drawing import Drawing

FONT_DATA = Path(__file__).parent / "data" / "fonts"
GLYPH_STYLE = {"stroke": "#1f2a44", "fill": "#3b4a6b", "stroke-width": 4.0}

_FONTS_HINT = "install the fonts extra: pip install sfwidgets[fonts]"


def _fonttools():
    try:
        from fontTools.pens.recordingPen import DecomposingRecordingPointPen
        from fontTools.ttLib import TTFont
    except ImportError as exc:
        raise ImportError(f"sfwidgets.fonts needs fontTools ({_FONTS_HINT})") from exc
    return TTFont, DecomposingRecordingPointPen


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
    out = [quad[i] if is_quad[i] else p0[i : i + 1] for i in range(len(idx_on))]
    return np.concatenate(out, axis=0)


def _glyph_name(font, glyph: str) -> str:
    order = font.getGlyphOrder()
    if glyph in order:
        return glyph
    if len(glyph) == 1:
        cmap = font.getBestCmap() or {}
        if ord(glyph) in cmap:
            return cmap[ord(glyph)]
    raise KeyError(f"glyph {glyph!r} is neither a glyph name nor a mapped character of this font")


def glyph_control_points(font_path, glyph: str, location: Mapping[str, float] | None = None):
    """TrueType contours of ``glyph`` at one location: list of ((n, 2) points, (n,) on-curve flags)."""
    TTFont, DecomposingRecordingPointPen = _fonttools()
    font = font_path if not isinstance(font_path, (str, Path)) else TTFont(str(font_path))
    return _control_points(font, _glyph_name(font, glyph), location, DecomposingRecordingPointPen)


def _control_points(font, name, location, pen_cls):
    if "glyf" not in font:
        raise ValueError("only TrueType-flavoured fonts (glyf table, quadratic outlines) are supported")
    axes = {a.axisTag: a for a in font["fvar"].axes} if "fvar" in font else {}
    for tag, value in (location or {}).items():
        if tag not in axes:
            raise ValueError(f"location names axis {tag!r}, which the font does not have (axes: {sorted(axes)})")
        ax = axes[tag]
        if not ax.minValue <= float(value) <= ax.maxValue:
            raise ValueError(f"axis {tag} = {value} is outside the font's range [{ax.minValue}, {ax.maxValue}]")
    glyphset = font.getGlyphSet(location=dict(location or {}), normalized=False)
    pen = pen_cls(glyphset)
    glyphset[name].drawPoints(pen)
    contours, current = [], None
    for op, args, _ in pen.value:
        if op == "beginPath":
            current = []
        elif op == "addPoint":
            (x, y), segment_type = args[0], args[1]
            current.append((x, y, segment_type is not None))
        elif op == "endPath":
            arr = np.array(current, dtype=np.float64).reshape(-1, 3)
            contours.append((arr[:, :2], arr[:, 2].astype(bool)))
            current = None
    return contours


def glyph_masters(
    font_path,
    glyph: str,
    locations: Sequence[Mapping[str, float]],
    samples_per_segment: int = 8,
    style: dict | None = None,
) -> list[Drawing]:
    """Point-compatible closed outlines of one glyph at several variable-font locations.

    ``glyph`` is a glyph name ("uni0079") or a character ("y"); ``locations`` are dicts
    of user-space axis values (unset axes take their defaults). Font units, y up.
    """
    TTFont, pen_cls = _fonttools()
    font = TTFont(str(font_path))
    name = _glyph_name(font, glyph)
    drawings = []
    for m, loc in enumerate(locations):
        contours = _control_points(font, name, loc, pen_cls)
        curves = [flatten_contour(p, on, samples_per_segment) for p, on in contours]
        if drawings and [len(c) for c in curves] != drawings[0].counts:
            raise ValueError(
                f"glyph {name!r} at location {m} has contour sizes {[len(c) for c in curves]}, "
                f"location 0 has {drawings[0].counts}: the outlines are not point-compatible"
            )
        n = len(curves)
        drawings.append(Drawing(curves, closed=[True] * n, style=[dict(style or GLYPH_STYLE) for _ in range(n)]))
    return drawings


def glyph_families() -> list[str]:
    """Set ids of the packaged glyph families."""
    return sorted(p.stem for p in FONT_DATA.glob("*.json"))


def load_glyph_family(set_id: str) -> tuple[list[Drawing], dict]:
    """Drawings (one per master, as stored: font units, y up) and the JSON metadata of a packaged family."""
    path = FONT_DATA / f"{set_id}.json"
    if not path.is_file():
        raise KeyError(f"no packaged glyph family {set_id!r}; available: {glyph_families()}")
    meta = json.loads(path.read_text(encoding="utf-8"))
    drawings = []
    for m, contours in enumerate(meta["contours"]):
        curves = []
        for c, contour in enumerate(contours):
            a = np.asarray(contour, dtype=np.float64)
            if a.ndim != 2 or a.shape[1] != 2 or len(a) < 3:
                raise ValueError(f"{path.name}: master {m} contour {c} is not a list of at least 3 [x, y] points")
            curves.append(a)
        drawings.append(Drawing(curves, closed=[True] * len(curves), style=[dict(GLYPH_STYLE) for _ in curves]))
    return drawings, meta


__all__ = ["glyph_masters", "load_glyph_family", "glyph_families", "glyph_control_points", "flatten_contour"]
