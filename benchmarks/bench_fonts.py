"""Variable fonts as users have them: time per glyph_masters call cold and warm, glyphs changed by
GSUB FeatureVariations, and the time of a full scan_glyphs (plain script; prints its figures).

The full fonts are the npm ``@fontsource-variable`` WOFF2 files (not vendored): give the
directory where the packages are unpacked (DIR/<name>-<version>/package/...), e.g. after
``cd /tmp/fontpkgs && npm pack @fontsource-variable/material-symbols-outlined`` and the
same for ``recursive`` and ``inter``, each ``tar xzf`` into a directory of its name. Without
the directory the vendored subsets in tests/data/fonts are timed instead (no scan).

    .venv/bin/python benchmarks/bench_fonts.py /tmp/fontpkgs            # cold/warm, substitutions
    .venv/bin/python benchmarks/bench_fonts.py /tmp/fontpkgs --scan     # + the full Material scan
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from sfwidgets.fonts import clear_font_cache, glyph_masters, open_font, scan_glyphs, substitutions_at

ROOT = Path(__file__).resolve().parents[1]
FONTS = {
    # name: (package dir, file, glyph, master locations, locations whose substitutions are counted)
    "Material Symbols": (
        "fontsource-variable-material-symbols-outlined-5.3.8",
        "files/material-symbols-outlined-latin-full-normal.woff2",
        "home",
        [{"wght": 100}, {"wght": 700}, {"opsz": 48}],
        [{"FILL": 1}],
    ),
    "Recursive": (
        "fontsource-variable-recursive-5.3.0",
        "files/recursive-latin-full-normal.woff2",
        "g",
        [{"wght": 300}, {"wght": 1000}, {"CASL": 1}],
        [{"MONO": 1}, {"slnt": -15}, {"MONO": 1, "slnt": -15}],
    ),
    "Inter": (
        "fontsource-variable-inter-5.3.2",
        "files/inter-latin-standard-normal.woff2",
        "e",
        [{"wght": 100}, {"wght": 900}, {"opsz": 32}],
        [{"wght": 900, "opsz": 32}],
    ),
}
SUBSETS = {
    "Material Symbols": "MaterialSymbolsOutlined-subset.woff2",
    "Recursive": "Recursive-subset.woff2",
    "Inter": "Inter-subset.woff2",
}
SCAN_LOCATIONS = [{"wght": 100}, {"wght": 700}, {"opsz": 48}]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("packages", nargs="?", type=Path, help="directory of the unpacked npm packages")
    parser.add_argument("--scan", action="store_true", help="also time scan_glyphs over all of Material Symbols")
    args = parser.parse_args()
    paths = {}
    for name, (pkg, file, *_) in FONTS.items():
        paths[name] = (
            args.packages / pkg / "package" / file if args.packages else ROOT / "tests/data/fonts" / SUBSETS[name]
        )
    print("glyph_masters per call (same process; cold = first call, opens the font):")
    for name, (_, _, glyph, locs, _) in FONTS.items():
        clear_font_cache()
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            glyph_masters(paths[name], glyph, locs)
            times.append(time.perf_counter() - t0)
        warm = min(times[1:])
        print(
            f"  {name:17s} {paths[name].stat().st_size / 1e6:6.2f} MB  cold {times[0]:7.3f} s  "
            f"warm {warm * 1e3:7.1f} ms  warm/cold {warm / times[0]:6.2%}"
        )
    print("glyphs changed by GSUB FeatureVariations:")
    for name, (*_, sub_locs) in FONTS.items():
        font = open_font(paths[name])
        n = len(font.ttfont.getGlyphOrder())
        for loc in sub_locs:
            changed = substitutions_at(font, loc)
            example = ", ".join(f"{a} -> {b}" for a, b in list(changed.items())[:2])
            print(f"  {name:17s} at {loc}: {len(changed):,} of {n:,} glyphs{'  (' + example + ')' if example else ''}")
    if args.scan and args.packages:
        font = open_font(paths["Material Symbols"])
        n = len(font.ttfont.getGlyphOrder())
        t0 = time.perf_counter()
        hits = scan_glyphs(font, SCAN_LOCATIONS, progress=True)
        dt = time.perf_counter() - t0
        top = ", ".join(f"{h.glyph} ({h.illegal_share:.0%})" for h in hits[:8])
        print(f"scan_glyphs, Material Symbols, {n:,} glyphs over {SCAN_LOCATIONS}: {dt:.0f} s, {len(hits)} hits: {top}")


if __name__ == "__main__":
    main()
