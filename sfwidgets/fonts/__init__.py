"""Glyph outlines from variable fonts as registered drawings (the geometry layer).

One module per job:

- ``sources``: open any font source (path, ``TTFont``, bytes, file-like; WOFF2 too) once per
  process, cached by content hash;
- ``substitution``: the glyph the font's layout shows at a location (GSUB FeatureVariations);
- ``outlines``: glyph outlines at locations, flattened into point-compatible drawings (``Drawing``);
- ``legality``: the glyph rule, optionally taking the first master's overlaps as designed;
- ``scan``: find the glyphs of a font whose family is worth authoring;
- ``packaged``: the Roboto Flex families in ``sfwidgets/data/fonts``.

Coordinates stay in font units with y up, as in the font and the packaged data.
"""

from .legality import GlyphRule, glyph_rule
from .outlines import GLYPH_STYLE as GLYPH_STYLE  # constants: importable, not in __all__ (the API pages list callables)
from .outlines import (
    IncompatibleGlyphError,
    check_location,
    flatten_contour,
    glyph_control_points,
    glyph_masters,
    glyph_name,
    glyph_outlines,
)
from .packaged import FONT_DATA as FONT_DATA
from .packaged import glyph_families, load_glyph_family
from .scan import ScanHit, scan_glyphs
from .sources import LoadedFont, clear_font_cache, open_font
from .substitution import shown_glyph, substitutions_at

__all__ = [
    "GlyphRule",
    "IncompatibleGlyphError",
    "LoadedFont",
    "ScanHit",
    "check_location",
    "clear_font_cache",
    "flatten_contour",
    "glyph_control_points",
    "glyph_families",
    "glyph_masters",
    "glyph_name",
    "glyph_outlines",
    "glyph_rule",
    "load_glyph_family",
    "open_font",
    "scan_glyphs",
    "shown_glyph",
    "substitutions_at",
]
