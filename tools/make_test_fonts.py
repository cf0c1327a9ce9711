"""Write the small variable-font subsets the font tests use (tests/data/fonts/*.woff2) and the
one the glyph notebook uses (sfwidgets/data/fonts/Recursive-glyphs.woff2).

Each subset keeps a few characters of an npm ``@fontsource-variable`` package's variable WOFF2
(SIL OFL 1.1), every glyph GSUB can substitute for them (their closure: ``home.fill``,
``g.mono``, ...), the GSUB FeatureVariations and the variation tables (fvar, gvar, avar), and
writes WOFF2 beside the package's licence. Run from the repository root (needs npm, or
``--packages DIR`` holding the unpacked packages as DIR/<package>/package/...):

    python tools/make_test_fonts.py            # npm pack into a temporary directory
    python tools/make_test_fonts.py --packages /tmp/fontpkgs
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

from fontTools import subset
from fontTools.ttLib import TTFont

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "data" / "fonts"
PACKAGED = ROOT / "sfwidgets" / "data" / "fonts"

# (npm package, version, file in the package, output path without suffix, characters kept)
SUBSETS = [
    (
        "@fontsource-variable/material-symbols-outlined",
        "5.3.8",
        "files/material-symbols-outlined-latin-full-normal.woff2",
        OUT / "MaterialSymbolsOutlined-subset",
        "\ue9b2\ue87e\uf09a\ue8b8\uef7a",  # home, favorite, star, settings, search (no fill glyph)
    ),
    (
        "@fontsource-variable/recursive",
        "5.3.0",
        "files/recursive-latin-full-normal.woff2",
        OUT / "Recursive-subset",
        "gfilreS8a% ",
    ),
    (
        "@fontsource-variable/recursive",
        "5.3.0",
        "files/recursive-latin-full-normal.woff2",
        PACKAGED / "Recursive-glyphs",  # the glyph notebook's second font: % (found by scan_glyphs), e, g
        "%eg",
    ),
    (
        "@fontsource-variable/inter",
        "5.3.2",
        "files/inter-latin-standard-normal.woff2",
        OUT / "Inter-subset",
        "eR&yo ",
    ),
]


def unpacked(package: str, version: str, packages: Path | None, scratch: Path) -> Path:
    """The unpacked npm package directory (DIR/<name>-<version>/package)."""
    stem = package.lstrip("@").replace("/", "-") + f"-{version}"
    if packages is not None:
        return packages / stem / "package"
    subprocess.run(["npm", "pack", f"{package}@{version}"], cwd=scratch, check=True, capture_output=True)
    with tarfile.open(scratch / f"{stem}.tgz") as tar:
        tar.extractall(scratch / stem, filter="data")
    return scratch / stem / "package"


def make_subset(source: Path, text: str, out: Path) -> None:
    options = subset.Options()
    options.layout_features = ["*"]  # every feature, so FeatureVariations (rvrn, rclt, ...) survive
    options.flavor = "woff2"
    options.name_IDs = ["*"]
    options.notdef_outline = True
    options.hinting = False
    options.glyph_names = True  # post names, so HarfBuzz and the tests can name glyphs
    font = TTFont(str(source), recalcTimestamp=False)  # the same bytes on every run
    subsetter = subset.Subsetter(options)
    subsetter.populate(text=text)
    subsetter.subset(font)
    font.flavor = "woff2"
    font.save(str(out))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--packages", type=Path, default=None, help="directory of unpacked npm packages")
    args = parser.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for package, version, file, stem, text in SUBSETS:
            root = unpacked(package, version, args.packages, Path(tmp))
            out = stem.with_name(stem.name + ".woff2")
            make_subset(root / file, text, out)
            licence = stem.with_name(stem.name + "-OFL.txt")
            licence.write_text((root / "LICENSE").read_text(encoding="utf-8"), encoding="utf-8")
            print(f"{out.relative_to(ROOT)}: {out.stat().st_size:,} bytes from {package}@{version}/{file}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
