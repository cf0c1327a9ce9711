"""The glyph a font shows at a location: GSUB FeatureVariations.

Variable fonts swap glyphs at some axis values (Material Symbols shows ``home.fill`` for ``home``
at FILL >= 0.99, Recursive ``g.mono`` for ``g`` at MONO >= 0.5) through the GSUB table's
FeatureVariations: at a location, the first FeatureVariation record whose conditions all hold
replaces some features' lookup lists (``rvrn``, or any feature a shaper applies by default, such
as ``rclt``). Here the single substitutions those replacements add are applied to a lone glyph,
in lookup order (``rvrn`` first, as shapers do), which is what HarfBuzz shows for that glyph's
character at that location (``tests/test_fonts_layout.py`` checks it against HarfBuzz).

Locations are user-space axis values; conditions are compared in normalised coordinates
(``avar`` applied, rounded to F2Dot14 as shapers do).
"""

from __future__ import annotations

from collections.abc import Mapping

from .sources import LoadedFont

#: features a shaper applies to plain horizontal text: a FeatureVariation of any other
#: feature (a stylistic set, say) changes nothing unless the user turns the feature on
DEFAULT_FEATURES = frozenset({"rvrn", "ccmp", "locl", "rlig", "rclt", "calt", "clig", "liga"})


def axes_of(font: LoadedFont) -> dict:
    """{axis tag: (min, default, max)} in user space ({} for a static font)."""

    def make():
        ft = font.ttfont
        if "fvar" not in ft:
            return {}
        return {a.axisTag: (a.minValue, a.defaultValue, a.maxValue) for a in ft["fvar"].axes}

    return font.memo("axes", make)


def normalized_location(font: LoadedFont, location: Mapping[str, float]) -> dict[str, float]:
    """Every axis of the font normalised to [-1, 1] (unset axes at 0), avar applied, F2Dot14."""
    from fontTools.varLib.models import normalizeValue, piecewiseLinearMap

    axes = axes_of(font)
    avar = font.ttfont["avar"].segments if "avar" in font.ttfont else {}
    out = {}
    for tag, triple in axes.items():
        v = normalizeValue(float(location.get(tag, triple[1])), triple)
        if avar.get(tag):
            v = piecewiseLinearMap(v, avar[tag])
        out[tag] = round(v * 16384) / 16384
    return out


def _single_mapping(lookup) -> dict | None:
    """{glyph: substitute} of a single-substitution lookup (type 1, or 7 wrapping 1), else None."""
    mapping: dict = {}
    for sub in lookup.SubTable:
        table = sub.ExtSubTable if getattr(sub, "LookupType", lookup.LookupType) == 7 else sub
        if getattr(table, "LookupType", None) != 1:
            return None
        for src, dst in table.mapping.items():
            mapping.setdefault(src, dst)  # the first subtable that covers a glyph wins
    return mapping


def _records(font: LoadedFont) -> list:
    """[(conditions [(tag, min, max)], [lookup mappings in application order])] per record."""

    def make():
        ft = font.ttfont
        if "GSUB" not in ft or "fvar" not in ft:
            return []
        gsub = ft["GSUB"].table
        variations = getattr(gsub, "FeatureVariations", None)
        if variations is None or gsub.FeatureList is None or gsub.LookupList is None:
            return []
        tags = [a.axisTag for a in ft["fvar"].axes]
        features = gsub.FeatureList.FeatureRecord
        lookups = gsub.LookupList.Lookup
        records = []
        for rec in variations.FeatureVariationRecord:
            conditions = []
            for cond in rec.ConditionSet.ConditionTable if rec.ConditionSet else []:
                if cond.Format != 1:  # other formats (combinations) are not read: the record never applies
                    conditions = None
                    break
                conditions.append((tags[cond.AxisIndex], cond.FilterRangeMinValue, cond.FilterRangeMaxValue))
            order = []
            for sub in rec.FeatureTableSubstitution.SubstitutionRecord:
                feature = features[sub.FeatureIndex]
                if feature.FeatureTag not in DEFAULT_FEATURES:
                    continue
                added = set(sub.Feature.LookupListIndex) - set(feature.Feature.LookupListIndex)
                order += [(feature.FeatureTag != "rvrn", i) for i in added]
            mappings = [m for _, i in sorted(set(order)) if (m := _single_mapping(lookups[i])) is not None]
            records.append((conditions, mappings))
        return records

    return font.memo("feature_variations", make)


def active_mappings(font: LoadedFont, location: Mapping[str, float]) -> list[dict]:
    """The single substitutions FeatureVariations add at ``location`` (user space), in order."""
    records = _records(font)
    if not records:
        return []
    norm = normalized_location(font, location)
    for conditions, mappings in records:
        if conditions is not None and all(lo <= norm[tag] <= hi for tag, lo, hi in conditions):
            return mappings
    return []


def shown_glyph(font: LoadedFont, name: str, location: Mapping[str, float]) -> str:
    """The glyph the font's layout shows for glyph ``name`` at ``location``."""
    for mapping in active_mappings(font, location):
        name = mapping.get(name, name)
    return name


def substitutions_at(font: LoadedFont, location: Mapping[str, float]) -> dict[str, str]:
    """{glyph: the glyph shown instead} for every glyph FeatureVariations change at ``location``."""
    out = {}
    for name in font.ttfont.getGlyphOrder():
        shown = shown_glyph(font, name, location)
        if shown != name:
            out[name] = shown
    return out
