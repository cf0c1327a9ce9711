"""The glyph the font shows at a location (GSUB FeatureVariations), checked against HarfBuzz.

HarfBuzz shapes the character at the variation; the glyph it picks and that glyph's outline
(its drawn points, implied on-curve midpoints included) must be the glyph and the outline
``sfwidgets.fonts`` gives there. Test fonts: small subsets in tests/data/fonts (README there).
"""

import io
from pathlib import Path

import numpy as np
import pytest
import uharfbuzz as hb
from fontTools.ttLib import TTFont

import sfwidgets as sf
from sfwidgets.fonts import IncompatibleGlyphError, glyph_control_points, glyph_masters, open_font, shown_glyph

DATA = Path(__file__).parent / "data" / "fonts"
MATERIAL = DATA / "MaterialSymbolsOutlined-subset.woff2"
RECURSIVE = DATA / "Recursive-subset.woff2"


class PointsPen:
    """Every point HarfBuzz draws, one list per contour."""

    def __init__(self):
        self.contours = []

    def moveTo(self, p):
        self.contours.append([p])

    def lineTo(self, p):
        self.contours[-1].append(p)

    def qCurveTo(self, *ps):
        self.contours[-1].extend(ps)

    def curveTo(self, *ps):
        self.contours[-1].extend(ps)

    def closePath(self):
        if len(self.contours[-1]) > 1 and self.contours[-1][-1] == self.contours[-1][0]:
            self.contours[-1].pop()  # the closing segment's end point is the start point

    endPath = closePath


@pytest.fixture(scope="module")
def hb_fonts():
    """HarfBuzz fonts of the subsets (HarfBuzz reads TTF, not WOFF2: decompressed by fontTools)."""
    out = {}
    for path in (MATERIAL, RECURSIVE):
        ttf = TTFont(str(path))
        ttf.flavor = None
        buf = io.BytesIO()
        ttf.save(buf)
        out[path] = hb.Font(hb.Face(buf.getvalue()))
    return out


def harfbuzz(hb_font, char, location):
    """(glyph name, contours of drawn points) HarfBuzz shows for ``char`` at ``location``."""
    hb_font.set_variations(location)
    buf = hb.Buffer()
    buf.add_str(char)
    buf.guess_segment_properties()
    hb.shape(hb_font, buf, {})
    assert len(buf.glyph_infos) == 1
    gid = buf.glyph_infos[0].codepoint
    pen = PointsPen()
    hb_font.draw_glyph_with_pen(gid, pen)
    return hb_font.get_glyph_name(gid), pen.contours


def drawn_points(points, on):
    """A TrueType contour as a shaper draws it: from the first on-curve point, implied on-curve
    midpoints between consecutive off-curve points inserted."""
    start = int(np.argmax(on))
    pts, on = np.roll(points, -start, axis=0), np.roll(on, -start)
    out = []
    for k in range(len(pts)):
        out.append(pts[k])
        if not on[k] and not on[(k + 1) % len(pts)]:
            out.append((pts[k] + pts[(k + 1) % len(pts)]) / 2)
    return np.array(out)


CASES = [
    # (font, character, location, glyph HarfBuzz must show)
    (MATERIAL, "\ue9b2", {"FILL": 0}, "home"),
    (MATERIAL, "\ue9b2", {"FILL": 0.98}, "home"),
    (MATERIAL, "\ue9b2", {"FILL": 0.99}, "home.fill"),
    (MATERIAL, "\ue9b2", {"FILL": 1, "wght": 700, "opsz": 48}, "home.fill"),
    (MATERIAL, "\ue87e", {"FILL": 1, "GRAD": -50}, "favorite.fill"),
    (MATERIAL, "\uef7a", {"FILL": 1}, "search"),  # no fill glyph: unchanged
    (RECURSIVE, "g", {"MONO": 0}, "g"),
    (RECURSIVE, "g", {"MONO": 1}, "g.mono"),
    (RECURSIVE, "g", {"MONO": 0.6, "wght": 800}, "g.mono"),
    (RECURSIVE, "a", {"slnt": -15}, "a.italic"),
    (RECURSIVE, "a", {"slnt": -15, "CRSV": 0}, "a"),
    (RECURSIVE, "l", {"MONO": 1, "slnt": -15, "CRSV": 1}, "l.italic"),  # the italic wins over mono there
]


@pytest.mark.parametrize(("path", "char", "location", "expected"), CASES)
def test_shown_glyph_and_outline_are_harfbuzz(hb_fonts, path, char, location, expected):
    hb_name, hb_contours = harfbuzz(hb_fonts[path], char, location)
    assert hb_name == expected  # the case list itself is what HarfBuzz shows
    font = open_font(path)
    assert shown_glyph(font, font.ttfont.getBestCmap()[ord(char)], location) == hb_name
    ours = glyph_control_points(path, char, location)
    assert len(ours) == len(hb_contours)
    for (pts, on), theirs in zip(ours, hb_contours):
        np.testing.assert_allclose(drawn_points(pts, on), np.array(theirs), atol=1e-6)
    # and the masters are that glyph's outline
    drawing = glyph_masters(path, char, [location], samples_per_segment=2)[0]
    assert drawing.counts == [len(sf.fonts.flatten_contour(p, on, 2)) for p, on in ours]


def test_substitute_false_keeps_the_glyph_asked_for():
    base = glyph_control_points(RECURSIVE, "g", {"MONO": 0})
    kept = glyph_control_points(RECURSIVE, "g", {"MONO": 1}, substitute=False)
    assert [len(p) for p, _ in kept] == [len(p) for p, _ in base]


def test_structure_change_is_refused_with_the_way_on():
    with pytest.raises(IncompatibleGlyphError, match=r"'g' at locations\[0\] and 'g.mono' at locations\[1\]") as e:
        glyph_masters(RECURSIVE, "g", [{"MONO": 0}, {"MONO": 1}])
    assert "sf.register" in str(e.value) and isinstance(e.value, sf.ArgumentError)
    drawings, shown = sf.fonts.glyph_outlines(RECURSIVE, "g", [{"MONO": 0}, {"MONO": 1}])
    assert shown == ["g", "g.mono"] and len(drawings) == 2


def test_fill_switch_is_compatible_where_the_fill_glyph_is():
    # home and home.fill differ in structure: the masters either side of FILL 0.99 are refused
    with pytest.raises(IncompatibleGlyphError, match="home.fill"):
        glyph_masters(MATERIAL, "home", [{"FILL": 0}, {"FILL": 1}])
    masters = glyph_masters(MATERIAL, "home", [{"FILL": 1, "wght": 100}, {"FILL": 1, "wght": 700}])
    fill = glyph_masters(MATERIAL, "home.fill", [{"FILL": 1, "wght": 100}], substitute=False)[0]
    np.testing.assert_array_equal(masters[0].points, fill.points)
