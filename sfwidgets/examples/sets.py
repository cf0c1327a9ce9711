"""The bundled example sets: registered drawings, a legality oracle and a description.

The drawn sets are SVG files in ``data/`` (authored by ``tools/make_examples.py``) read
back with ``Drawing.from_svg``; the glyph sets are the packaged variable-font families
(``sfwidgets/data/fonts``), flipped to y-down so that they show upright in SVG.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from ..geometry.drawing import Drawing, stack_points
from .oracles import CurveRule, all_pairs

DATA = Path(__file__).parent / "data"


@dataclass
class ExampleSet:
    """Registered example drawings with the oracle that says which blends are legal."""

    name: str
    description: str
    drawings: list[Drawing]
    rule: CurveRule = field(repr=False)
    curve_names: list[str] = field(default_factory=list, repr=False)
    rendering: str = "linear"
    source: str = ""

    def oracle(self, drawing: Drawing) -> bool:
        """True if ``drawing`` (this set's topology) is legal."""
        return self.rule.check(drawing)

    def oracle_batch(self, points) -> np.ndarray:
        """(k,) bool legality of a (k, N, 2) array of blended points (vectorised)."""
        return self.rule.check_batch(points)

    @property
    def points(self) -> np.ndarray:
        """(n_d, N, 2) points of the example drawings."""
        return stack_points(self.drawings)

    def blend(self, weights) -> np.ndarray:
        """(k, N, 2) linear blends for (k, n_d) weights (a single (n_d,) vector gives k = 1)."""
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        if w.ndim != 2 or w.shape[1] != len(self.drawings):
            raise ValueError(
                f"{self.name}: expected weights of shape (k, {len(self.drawings)}), got {np.shape(weights)}"
            )
        return np.einsum("kd,dnc->knc", w, self.points)

    def __repr__(self) -> str:
        d = self.drawings[0]
        return (
            f"ExampleSet({self.name!r}: {len(self.drawings)} drawings, {len(d.curves)} curves, "
            f"{d.n_points} points, rendering={self.rendering!r})"
        )


@dataclass(frozen=True)
class _DrawnSpec:
    n_drawings: int
    description: str
    curve_names: tuple[str, ...]
    closed: tuple[bool, ...]
    rule: Callable[[], dict]


_HANDS = ("left hand", "right hand")
_ISLANDS = ("island A", "island B", "island C")
_PALM = (
    "trunk",
    "frond 1",
    "frond 2",
    "frond 3",
    "frond 4",
    "frond 5 (bottom right)",
    "coconut 1",
    "coconut 2",
    "coconut 3",
)
_FLOWER = ("stem",) + tuple(f"petal {i}" for i in range(1, 7)) + ("centre",)
_FIGURE = ("torso", "head", "left arm", "right arm", "left leg", "right leg")

_DRAWN = {
    "hands": _DrawnSpec(
        3,
        "Two hands (closed outlines with fingers) held apart, passing above and below each other, "
        "and reaching towards each other; legal iff the two hands do not touch or overlap.",
        _HANDS,
        (True, True),
        lambda: dict(apart=((0, 1),)),
    ),
    "islands": _DrawnSpec(
        3,
        "Three islands with wiggly coastlines that drift and reshape (two of them trade places); "
        "legal iff no coastline crosses or touches itself and no two islands touch or overlap.",
        _ISLANDS,
        (True,) * 3,
        lambda: dict(simple=(0, 1, 2), apart=all_pairs(range(3))),
    ),
    "palm": _DrawnSpec(
        4,
        "A palm tree (trunk, three coconuts, five fronds drawn as zigzag leaflets) in the wind, "
        "its bottom-right frond curling one way, the other way or not at all; legal iff no frond "
        "crosses or touches itself or another frond.",
        _PALM,
        (True,) + (False,) * 5 + (True,) * 3,
        lambda: dict(simple=(1, 2, 3, 4, 5), apart=all_pairs((1, 2, 3, 4, 5))),
    ),
    "flowers": _DrawnSpec(
        4,
        "A flower (stem, six petals, centre) whose petals change width, tilt and placement "
        "around the centre; legal iff no petal touches or overlaps another petal or the centre.",
        _FLOWER,
        (False,) + (True,) * 7,
        lambda: dict(apart=all_pairs(range(1, 7)) + all_pairs(range(1, 7), (7,))),
    ),
    "figure": _DrawnSpec(
        4,
        "A cartoon figure (torso and head as outlines, arms and legs as strokes) standing, "
        "cheering, kicking and reaching over its head; legal iff no limb touches the torso, "
        "the head or another limb.",
        _FIGURE,
        (True, True, False, False, False, False),
        lambda: dict(apart=all_pairs((2, 3, 4, 5), (0, 1)) + all_pairs((2, 3, 4, 5))),
    ),
    "figure5": _DrawnSpec(
        5,
        "The cartoon figure of the set figure with a fifth pose, one leg kicked out sideways and one arm "
        "reaching over its head the other way; legal iff no limb touches the torso, the head or another limb.",
        _FIGURE,
        (True, True, False, False, False, False),
        lambda: dict(apart=all_pairs((2, 3, 4, 5), (0, 1)) + all_pairs((2, 3, 4, 5))),
    ),
    "figure6": _DrawnSpec(
        6,
        "The cartoon figure of the set figure5 with a sixth pose, its mirror image with the other leg "
        "kicked out and the other arm over its head; legal iff no limb touches the torso, the head or "
        "another limb.",
        _FIGURE,
        (True, True, False, False, False, False),
        lambda: dict(apart=all_pairs((2, 3, 4, 5), (0, 1)) + all_pairs((2, 3, 4, 5))),
    ),
}

_GLYPHS = {
    "glyph_y": "robotoflex_y_3masters",
    "glyph_guillemotright": "robotoflex_guillemotright_3masters",
    "glyph_s5": "robotoflex_s_5masters",
    "glyph_guillemotright6": "robotoflex_guillemotright_6masters",
}

_NAMES = [
    "hands",
    "islands",
    "palm",
    "flowers",
    "figure",
    "glyph_y",
    "glyph_guillemotright",
    "figure5",
    "figure6",
    "glyph_s5",
    "glyph_guillemotright6",
]


def names() -> list[str]:
    """Names of the bundled example sets."""
    return list(_NAMES)


def load(name: str) -> ExampleSet:
    """The example set ``name`` (see ``names()``)."""
    if name not in _NAMES:
        raise KeyError(f"no example set {name!r}; the sets are: {', '.join(_NAMES)}")
    if name in _GLYPHS:
        return _load_glyph_set(name)
    spec = _DRAWN[name]
    drawings = list(_read_drawn(name))
    d0 = drawings[0]
    rule = CurveRule(tuple(d0.counts), tuple(d0.closed), **spec.rule())
    return ExampleSet(
        name,
        spec.description,
        drawings,
        rule,
        list(spec.curve_names),
        "linear",
        source=f"sfwidgets/examples/data/{name}_*.svg",
    )


@cache
def _read_drawn(name: str) -> tuple[Drawing, ...]:
    spec = _DRAWN[name]
    drawings = []
    for i in range(1, spec.n_drawings + 1):
        path = DATA / f"{name}_{i}.svg"
        if not path.is_file():
            raise FileNotFoundError(
                f"example set {name!r}: missing drawing file {path} (regenerate with tools/make_examples.py)"
            )
        d = Drawing.from_svg(path)
        if tuple(d.closed) != spec.closed:
            raise ValueError(
                f"{path.name}: expected {len(spec.closed)} curves with closed flags "
                f"{list(spec.closed)}, read {len(d.curves)} curves with {d.closed}"
            )
        drawings.append(d)
    try:
        stack_points(drawings)
    except ValueError as exc:
        raise ValueError(f"example set {name!r}: the drawings in {DATA} are not registered: {exc}") from exc
    return tuple(drawings)


def glyph_rule(first_master: Drawing) -> CurveRule:
    """The glyph sets' legality rule for drawings of these contours flipped to y-down.

    Every contour stays a simple ring of nonzero area, and contours apart in the first master
    (font units, y up) do not touch or cross.
    """
    from shapely.geometry import LinearRing

    rings = [LinearRing(c) for c in first_master.curves]
    apart = tuple((i, j) for i, j in all_pairs(range(len(rings))) if not rings[i].intersects(rings[j]))
    n = len(first_master.curves)
    return CurveRule(
        tuple(first_master.counts),
        tuple(first_master.closed),
        simple=tuple(range(n)),
        apart=apart,
        mode="boundary",
        min_abs_area=1e-6,
        y_sign=-1.0,
    )


def _load_glyph_set(name: str) -> ExampleSet:
    from ..fonts import load_glyph_family

    set_id = _GLYPHS[name]
    masters, meta = load_glyph_family(set_id)
    flipped = [d.with_points(d.points * np.array([1.0, -1.0])) for d in masters]
    d0 = flipped[0]
    rule = glyph_rule(masters[0])
    n = len(d0.curves)
    contours = "one closed contour" if n == 1 else f"{n} closed contours"
    description = (
        f"The glyph {meta['glyph']} ({meta['glyph_name']}) of the Roboto Flex variable font "
        f"at {meta['num_masters']} masters, {contours} in font units flipped to y-down; "
        "legal iff the packaged labels' rule holds: every contour stays a simple ring of "
        "nonzero area" + (" and contours apart in the first master do not touch or cross." if rule.apart else ".")
    )
    return ExampleSet(
        name,
        description,
        flipped,
        rule,
        [f"contour {i}" for i in range(n)],
        "linear",
        source=f"sfwidgets/data/fonts/{set_id}.json",
    )
