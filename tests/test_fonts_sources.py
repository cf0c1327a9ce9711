"""Any font source (path, TTFont, bytes, file-like; WOFF2), the content-keyed cache, and the
errors a user gets for the mistakes a new user makes."""

import io
from pathlib import Path

import numpy as np
import pytest
from fontTools.ttLib import TTFont

import sfwidgets as sf
from sfwidgets.checks import ArgumentKeyError, ArgumentTypeError
from sfwidgets.fonts import clear_font_cache, glyph_control_points, glyph_masters, open_font

DATA = Path(__file__).parent / "data" / "fonts"
RECURSIVE = DATA / "Recursive-subset.woff2"
INTER = DATA / "Inter-subset.woff2"
LOCS = [{"wght": 300}, {"wght": 1000}]


def test_every_source_gives_the_same_masters():
    reference = glyph_masters(RECURSIVE, "e", LOCS)
    data = RECURSIVE.read_bytes()
    ttf = TTFont(str(RECURSIVE))
    plain = io.BytesIO()
    ttf.flavor = None
    ttf.save(plain)  # the same font as an uncompressed TTF
    for source in (str(RECURSIVE), data, bytearray(data), io.BytesIO(data), TTFont(io.BytesIO(data)), plain.getvalue()):
        got = glyph_masters(source, "e", LOCS)
        for a, b in zip(got, reference):
            np.testing.assert_array_equal(a.points, b.points)
    # glyph_control_points takes them too
    assert len(glyph_control_points(io.BytesIO(data), "e", LOCS[0])) == len(glyph_control_points(RECURSIVE, "e"))


def test_cache_is_keyed_by_content():
    clear_font_cache()
    a = open_font(RECURSIVE)
    assert open_font(str(RECURSIVE)) is a  # same bytes, other spelling of the path
    assert open_font(RECURSIVE.read_bytes()) is a
    assert open_font(io.BytesIO(RECURSIVE.read_bytes())) is a
    assert open_font(INTER) is not a
    ttf = TTFont(str(INTER))
    assert open_font(ttf).ttfont is ttf and open_font(ttf) is open_font(ttf)  # a TTFont is used as given
    clear_font_cache()
    assert open_font(RECURSIVE) is not a


def test_bad_sources_are_named():
    with pytest.raises(FileNotFoundError, match="no font file at"):
        glyph_masters(DATA / "nope.woff2", "e", LOCS)
    with pytest.raises(sf.ArgumentError, match="could not read a font"):
        glyph_masters(b"not a font at all", "e", LOCS)
    with pytest.raises(ArgumentTypeError, match="binary mode"):
        glyph_masters(io.StringIO("text"), "e", LOCS)
    with pytest.raises(ArgumentTypeError, match="a font path, an open fontTools TTFont, the font's bytes"):
        glyph_masters(12, "e", LOCS)


def test_location_mistakes_name_the_argument():
    with pytest.raises(
        ArgumentTypeError, match=r"locations must be a list of dicts; got one dict .* wrap it in a list"
    ):
        glyph_masters(RECURSIVE, "e", {"wght": 300})
    with pytest.raises(sf.ArgumentError, match="locations must be a non-empty list of dicts, got an empty list"):
        glyph_masters(RECURSIVE, "e", [])
    with pytest.raises(ArgumentTypeError, match=r"locations\[1\] must be a dict, got 'wght'"):
        glyph_masters(RECURSIVE, "e", [{}, "wght"])
    with pytest.raises(
        ArgumentTypeError, match=r"locations\[0\]\['wght'\] must be a finite number >= 300 and <= 1000, got '400'"
    ):
        glyph_masters(RECURSIVE, "e", [{"wght": "400"}])
    with pytest.raises(
        sf.ArgumentError, match=r"locations\[1\]\['MONO'\] must be a finite number >= 0 and <= 1, got 2"
    ):
        glyph_masters(RECURSIVE, "e", [{}, {"MONO": 2}])
    with pytest.raises(
        ArgumentKeyError, match=r"locations\[0\]: axis 'mono' is not an axis of this font: 'CASL', 'CRSV', 'MONO'"
    ):
        glyph_masters(RECURSIVE, "e", [{"mono": 1}])
    with pytest.raises(sf.ArgumentError, match=r"location\['wght'\] must be a finite number"):
        glyph_control_points(RECURSIVE, "e", {"wght": float("nan")})


def test_glyph_mistakes_name_the_glyph():
    with pytest.raises(ArgumentKeyError, match="glyph 'Q' is neither a glyph name nor a character of this font") as e:
        glyph_masters(RECURSIVE, "Q", LOCS)
    assert isinstance(e.value, KeyError) and "glyphs, e.g." in str(e.value)
    with pytest.raises(ArgumentTypeError, match="glyph must be a glyph name or one character"):
        glyph_masters(RECURSIVE, 101, LOCS)
    for space in (" ", "space"):
        with pytest.raises(sf.ArgumentError, match=r"glyph '(space| )' \(space\) has no outline"):
            glyph_masters(RECURSIVE, space, LOCS)
    with pytest.raises(ArgumentTypeError, match="samples_per_segment must be an integer >= 1"):
        glyph_masters(RECURSIVE, "e", LOCS, samples_per_segment=2.0)
