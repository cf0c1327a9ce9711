"""Write the packaged glyph families with 5 and 6 masters (sfwidgets/data/fonts/*.json, *_labels.csv).

Each family is one glyph of the packaged Roboto Flex font (``RobotoFlex-latin-full.woff2``
next to the data, SIL OFL 1.1) at a few hand-picked axis locations, flattened with
``sfwidgets.fonts.glyph_masters`` (8 samples per quadratic segment) and stored in the
format of the 3-master families (see ``sfwidgets/data/fonts/README.md``). The labels are
the same rule, on the barycentric grid at resolution 1/10. Deterministic; needs fontTools
(the ``fonts`` extra).

    .venv/bin/python tools/make_glyph_families.py          # rewrite the files
    .venv/bin/python tools/make_glyph_families.py --check  # only verify the files are current
"""

from __future__ import annotations

import argparse
import csv
import io
import itertools
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sfwidgets.examples.oracles import CurveRule, all_pairs  # noqa: E402
from sfwidgets.fonts import FONT_DATA, glyph_control_points, glyph_masters  # noqa: E402

FONT = FONT_DATA / "RobotoFlex-latin-full.woff2"
TEMPLATE = FONT_DATA / "robotoflex_y_3masters.json"  # the source description is shared
SAMPLES = 8
RESOLUTION = 10
DECIMALS = 4

# set id -> (glyph, the masters' non-default axis values); master 0 decides which contour pairs are checked
FAMILIES: dict[str, tuple[str, list[dict[str, float]]]] = {
    "robotoflex_s_5masters": (
        "s",
        [
            {"wght": 100.0, "YTLC": 416.0},
            {"slnt": -10.0},
            {"wght": 100.0, "XTRA": 603.0},
            {"slnt": -10.0, "XTRA": 603.0},
            {"wght": 100.0, "YTLC": 570.0},
        ],
    ),
    "robotoflex_guillemotright_6masters": (
        "\u00bb",
        [
            {"GRAD": 150.0, "wdth": 151.0},
            {"wdth": 25.0, "XOPQ": 175.0},
            {"wdth": 25.0, "YOPQ": 25.0},
            {"wght": 100.0, "wdth": 25.0},
            {"GRAD": -200.0, "wdth": 151.0},
            {"wght": 1000.0, "GRAD": -200.0},
        ],
    ),
}

RULE = (
    "legal=1 unless (a) some contour's closed polyline is not simple (shapely LinearRing.is_simple is "
    "False, i.e. it crosses or touches itself) or has |signed area| <= 1e-6, or (b) two contours whose "
    "rings do NOT intersect in master 0 (the first master) intersect (shapely.intersects of the two "
    "LinearRings: crossing or touching) in the interpolation. Interpolation = sum_k w_k * master_k applied "
    "to the flattened 'contours' arrays exactly as stored in the JSON."
)


def barycentric_grid(n: int, resolution: int) -> np.ndarray:
    """Every weight vector (i_0, ..., i_{n-1}) / resolution with nonnegative integers summing to resolution."""
    rows = []
    for bars in itertools.combinations(range(resolution + n - 1), n - 1):
        edges = (-1,) + bars + (resolution + n - 1,)
        rows.append([edges[k + 1] - edges[k] - 1 for k in range(n)])
    return np.array(rows[::-1], dtype=np.float64) / resolution


def family_rule(contours0: list[np.ndarray]) -> CurveRule:
    """The packaged labels' rule for a family whose first master has these contours."""
    from shapely.geometry import LinearRing

    rings = [LinearRing(c) for c in contours0]
    apart = tuple((i, j) for i, j in all_pairs(range(len(rings))) if not rings[i].intersects(rings[j]))
    n = len(contours0)
    return CurveRule(
        tuple(len(c) for c in contours0),
        (True,) * n,
        simple=tuple(range(n)),
        apart=apart,
        mode="boundary",
        min_abs_area=1e-6,
    )


def build(set_id: str) -> dict[str, str]:
    """The JSON and CSV texts of one family, keyed by file name."""
    from fontTools.ttLib import TTFont

    glyph, nondefault = FAMILIES[set_id]
    font = TTFont(str(FONT))
    axes = {a.axisTag: a.defaultValue for a in font["fvar"].axes}
    locations = [{**axes, **loc} for loc in nondefault]
    masters = glyph_masters(FONT, glyph, locations, samples_per_segment=SAMPLES)
    contours = [[np.round(c, DECIMALS) + 0.0 for c in d.curves] for d in masters]
    rule = family_rule(contours[0])
    grid = barycentric_grid(len(masters), RESOLUTION)
    points = np.stack([np.concatenate(m) for m in contours])
    blends = np.einsum("kd,dnc->knc", grid, points)
    legal = rule.check_batch(blends)
    # which half of the rule fails, for the detail file
    self_hit = ~CurveRule(rule.counts, rule.closed, simple=rule.simple, min_abs_area=1e-6).check_batch(blends)
    pair_hit = ~CurveRule(rule.counts, rule.closed, apart=rule.apart, mode="boundary").check_batch(blends)
    if not rule.check_batch(points).all():
        raise ValueError(f"{set_id}: a master is illegal under the rule")
    name = font.getBestCmap()[ord(glyph)]
    control = [glyph_control_points(font, glyph, loc) for loc in locations]
    meta = json.loads(TEMPLATE.read_text(encoding="utf-8"))
    columns = [f"w{k}" for k in range(len(masters))] + ["legal"]
    payload = {
        "source": meta["source"],
        "source_details": meta["source_details"],
        "set_id": set_id,
        "glyph": glyph,
        "glyph_name": name,
        "unicode": f"U+{ord(glyph):04X}",
        "num_masters": len(masters),
        "locations": locations,
        "locations_nondefault": nondefault,
        "num_contours": len(contours[0]),
        "points_per_contour": [len(c) for c in contours[0]],
        "closed": True,
        "coordinates": "font units (unitsPerEm 2048), y up; each contour is closed, its last point is NOT repeated",
        "contours": [[c.tolist() for c in m] for m in contours],
        "control_points": [[np.column_stack([p, on.astype(float)]).tolist() for p, on in cs] for cs in control],
        "control_points_per_contour": [len(p) for p, _ in control[0]],
        "flattening": {
            "samples_per_quadratic_segment": SAMPLES,
            "description": "sfwidgets.fonts.glyph_masters(font, glyph, locations, samples_per_segment=8), "
            "coordinates rounded to 4 decimals (tools/make_glyph_families.py)",
        },
        "labels": {
            "file": f"{set_id}_labels.csv",
            "detail_file": f"{set_id}_labels_detail.csv",
            "columns": columns,
            "grid": f"all weight vectors (i_0/{RESOLUTION}, ..., i_{len(masters) - 1}/{RESOLUTION}) with "
            f"nonnegative integers i summing to {RESOLUTION}",
            "grid_resolution": RESOLUTION,
            "num_grid_points": len(grid),
            "rule": RULE,
            "contour_pairs_checked": [list(p) for p in rule.apart],
            "legal_fraction": float(legal.mean()),
            "num_legal": int(legal.sum()),
            "num_illegal_self_intersection": int(self_hit.sum()),
            "num_illegal_contour_intersection": int((pair_hit & ~self_hit).sum()),
        },
    }
    weights = [[repr(float(x)) for x in w] for w in grid]
    labels = _csv([columns] + [w + [int(ok)] for w, ok in zip(weights, legal)])
    detail = _csv(
        [columns + ["self_intersection", "contour_intersection"]]
        + [w + [int(ok), int(a), int(b)] for w, ok, a, b in zip(weights, legal, self_hit, pair_hit)]
    )
    return {
        f"{set_id}.json": json.dumps(payload, indent=1, ensure_ascii=False) + "\n",
        f"{set_id}_labels.csv": labels,
        f"{set_id}_labels_detail.csv": detail,
    }


def _csv(rows) -> str:
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(rows)
    return out.getvalue()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="verify the files instead of writing them")
    args = parser.parse_args(argv)
    stale = []
    for set_id in FAMILIES:
        for file_name, text in build(set_id).items():
            path = FONT_DATA / file_name
            if args.check:
                if not path.is_file() or path.read_text(encoding="utf-8") != text:
                    stale.append(file_name)
            else:
                path.write_text(text, encoding="utf-8")
    if stale:
        print("out of date:", ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
