"""Glyph families of 5 and 6 masters from a variable font we did not make (issue #15, fifth session).

The bundled glyph sets are all Roboto Flex. These families are Fraunces's ``s`` (Undercase Type,
SIL OFL 1.1) at axis points chosen so that 10-90 % of uniform random weights are illegal (at
opsz 9 the font shows ``s.alt``, a design of the same structure: blends that mix the two cross
themselves; eight other fonts' glyphs gave no illegal blend at all, benchmarks/README.md). The
font is not bundled: fetch it and give its path, e.g.

    cd /tmp/fontpkgs && npm pack @fontsource-variable/fraunces@5.3.2 \\
        && mkdir -p fraunces && tar xzf fontsource-variable-fraunces-5.3.2.tgz -C fraunces
    # the font: /tmp/fontpkgs/fraunces/package/files/fraunces-latin-full-normal.woff2

The benchmarks take it with ``--font-dir /tmp/fontpkgs`` (`FONT_DIR_ENV`, read by worker
processes too); a family's name is then a set name like a bundled one (``sf.examples.load``).
Masters are ``sf.fonts.glyph_masters`` (8 samples per segment), flipped to y-down as the bundled
glyph sets are, and judged by the bundled glyph rule (``sf.examples.glyph_rule``: every contour a
simple ring of nonzero area, contours apart in the first master stay apart).

    PYTHONPATH=$PWD .venv/bin/python benchmarks/foreign_families.py --font-dir /tmp/fontpkgs   # the check

prints each family's illegal share over 4,000 uniform weights and the smallest singular value
ratio of its centred masters (a degenerate simplex would be near 0). ``--scan FONT`` gives the
illegal shares of random master sets of other glyphs and fonts (`scan`): how these were found.
"""

from __future__ import annotations

import argparse
import itertools
import os
from functools import cache
from pathlib import Path

import numpy as np

import sfwidgets as sf
from sfwidgets.examples.sets import ExampleSet, glyph_rule

#: environment variable naming the directory of the unpacked npm packages (as --font-dir)
FONT_DIR_ENV = "SFW_BENCH_FONT_DIR"
#: font key -> (npm package with version, the file inside the directory of `FONT_DIR_ENV`)
FONTS = {
    "fraunces": ("@fontsource-variable/fraunces@5.3.2", "fraunces/package/files/fraunces-latin-full-normal.woff2"),
}


def _loc(opsz: float, wght: float, soft: float) -> dict[str, float]:
    return {"opsz": opsz, "wght": wght, "SOFT": soft}


#: family name -> (font key, glyph, master locations); chosen from random draws of axis points
#: (opsz 9/72/144, wght 100/500/900, SOFT 0/50/100) whose illegal share was between 10 and 90 %
FAMILIES = {
    "fraunces_s5a": (
        "fraunces",
        "s",
        [_loc(9, 100, 0), _loc(9, 900, 0), _loc(144, 500, 0), _loc(144, 500, 100), _loc(144, 900, 50)],
    ),
    "fraunces_s5b": (
        "fraunces",
        "s",
        [_loc(9, 100, 100), _loc(9, 900, 50), _loc(72, 100, 0), _loc(72, 100, 100), _loc(144, 100, 100)],
    ),
    "fraunces_s5c": (
        "fraunces",
        "s",
        [_loc(9, 900, 100), _loc(72, 500, 0), _loc(72, 500, 100), _loc(72, 900, 50), _loc(144, 900, 50)],
    ),
    "fraunces_s5d": (
        "fraunces",
        "s",
        [_loc(9, 100, 0), _loc(9, 100, 100), _loc(9, 500, 100), _loc(144, 500, 100), _loc(144, 900, 100)],
    ),
    "fraunces_s6a": (
        "fraunces",
        "s",
        [
            _loc(9, 500, 0),
            _loc(9, 900, 0),
            _loc(72, 100, 0),
            _loc(72, 100, 100),
            _loc(72, 500, 50),
            _loc(144, 500, 0),
        ],
    ),
    "fraunces_s6b": (
        "fraunces",
        "s",
        [
            _loc(9, 500, 0),
            _loc(72, 100, 100),
            _loc(72, 500, 0),
            _loc(144, 100, 100),
            _loc(144, 500, 0),
            _loc(144, 900, 50),
        ],
    ),
}


def font_path(key: str) -> Path:
    """The font file of `key` under the directory of `FONT_DIR_ENV` (SystemExit naming the npm command)."""
    package, rel = FONTS[key]
    root = os.environ.get(FONT_DIR_ENV)
    path = Path(root or ".") / rel
    if not root or not path.is_file():
        raise SystemExit(
            f"foreign family font {key!r}: no {rel} under {root!r}; fetch it with `npm pack {package}` and "
            f"unpack it there (see benchmarks/foreign_families.py), then pass --font-dir"
        )
    return path


@cache
def load_foreign(name: str) -> ExampleSet:
    """The family `name` of `FAMILIES` as an example set (y-down, the bundled glyph rule)."""
    key, glyph, locations = FAMILIES[name]
    masters = sf.fonts.glyph_masters(font_path(key), glyph, locations)
    flipped = [d.with_points(d.points * np.array([1.0, -1.0])) for d in masters]
    rule = glyph_rule(masters[0])
    return ExampleSet(
        name,
        f"{key} {glyph!r} at {len(locations)} masters {locations}",
        flipped,
        rule,
        [f"contour {i}" for i in range(len(flipped[0].curves))],
        "linear",
        source=f"{FONTS[key][0]} {FONTS[key][1]}",
    )


def load_set(name: str) -> ExampleSet:
    """A bundled example set, a family of `FAMILIES` (whose font is found through `FONT_DIR_ENV`), or a
    control set of `control_rules.CONTROLS` (bundled drawings, a rule that is not about contact)."""
    from control_rules import CONTROLS, load_control

    if name in CONTROLS:
        return load_control(name)
    return load_foreign(name) if name in FAMILIES else sf.examples.load(name)


def use_font_dir(path: str | None) -> None:
    """Point `load_set` (in this process and the workers it starts) at the unpacked packages."""
    if path:
        os.environ[FONT_DIR_ENV] = str(Path(path).resolve())


def check(names) -> None:
    """Each family's illegal share over 4,000 uniform weights and how far its masters are from degenerate."""
    for name in names:
        ex = load_foreign(name)
        n = len(ex.drawings)
        w = np.random.default_rng([1000, 0]).dirichlet(np.ones(n), size=4000)
        illegal = 1.0 - float(np.mean(ex.oracle_batch(ex.blend(w))))
        p = ex.points.reshape(n, -1)
        sv = np.linalg.svd(p[1:] - p[0], compute_uv=False)
        masters_legal = bool(ex.oracle_batch(ex.points).all())
        print(
            f"{name:<14} {n} masters, contours {ex.drawings[0].counts}: illegal {illegal:.3f}, "
            f"masters legal {masters_legal}, singular values min/max {sv.min() / sv.max():.4f}"
        )


def scan(font, glyphs: str, n: int = 5, draws: int = 5, seed: int = 1) -> None:
    """How many blends are illegal for glyphs of another font: for each glyph of 1-3 contours,
    `draws` random sets of `n` distinct axis points (each axis at its minimum, default or maximum),
    kept when every master is legal and the masters span n - 1 dimensions; the share of 300
    uniform weights the bundled glyph rule calls illegal, per kept set."""
    from sfwidgets.fonts.sources import open_font
    from sfwidgets.fonts.substitution import axes_of

    axes = {a: sorted(set(v)) for a, v in axes_of(open_font(font)).items()}
    grid = [dict(zip(axes, c)) for c in itertools.product(*axes.values())]
    rng = np.random.default_rng(seed)
    for glyph in glyphs:
        shares = []
        for _ in range(draws):
            locations = [grid[i] for i in sorted(rng.choice(len(grid), n, replace=False))]
            try:
                masters = sf.fonts.glyph_masters(font, glyph, locations)
            except (ValueError, KeyError):  # not in the font, or its structure changes between the points
                continue
            if len(masters[0].curves) > 3:
                break
            pts = np.stack([d.points * np.array([1.0, -1.0]) for d in masters])
            rule = glyph_rule(masters[0])
            sv = np.linalg.svd((pts[1:] - pts[0]).reshape(n - 1, -1), compute_uv=False)
            if sv.min() < 1e-3 * sv.max() or not rule.check_batch(pts).all():
                continue
            w = rng.dirichlet(np.ones(n), size=300)
            shares.append(1.0 - float(np.mean(rule.check_batch(np.einsum("kd,dnc->knc", w, pts)))))
        print(f"{glyph!r}: {len(shares)} sets kept, illegal shares {[round(x, 2) for x in shares]}", flush=True)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--font-dir", help="directory of the unpacked npm packages (the families' check)")
    ap.add_argument("--scan", metavar="FONT", help="instead: the illegal shares of glyphs of this font file")
    ap.add_argument("--glyphs", default="abcdefghjklmnpqrstuvwxyzACDGJSU235689", help="with --scan")
    args = ap.parse_args()
    if args.scan:
        scan(args.scan, args.glyphs)
    else:
        use_font_dir(args.font_dir)
        check(FAMILIES)
